// libFuzzer target: the bytes of a sample on each topic quadmpcd subscribes to (rt/cmd_vel
// Twist, rt/quadmpc/gait_cmd GaitCommand, rt/quadmpc/estop EStop, rt/imu Imu), through
// Cyclone's own receive path for them, without a network: dds_stream_normalize_data, which a
// reader runs on every payload before it accepts the sample, then dds_stream_read into the
// generated C struct from the type's descriptor ops, as a take does. The project has no CDR code
// of its own; this is what the daemon's readers do with what the wire brings.
//
// Input: byte 0 picks the topic, then the payload with its 4-byte encapsulation header
// (00 00 / 00 01: XCDR1 big / little endian; 00 06 / 00 07: XCDR2).
// Checked: a payload Cyclone accepts decodes without a memory error; re-encoding it
// (dds_stream_write) gives a payload that is accepted and re-encodes to the same bytes; decoded
// commands go through the daemon's conversion into CommandFilter (CheckedFilter's invariants),
// and IMU readings through the daemon's check (usable_imu_sample).
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/q_protocol.h>

#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "checked_filter.hpp"
#include "quadmpc/dds/conversions.hpp"
#include "quadmpc/dds/imu_input.hpp"
#include "quadmpc/dds/messages.hpp"

using namespace quadmpc::dds;
using fuzz::require;

namespace {

// An aligned, writable copy (normalization swaps in place), as Cyclone's receive buffers are.
struct Payload {
  std::vector<std::uint64_t> words;
  std::uint32_t size = 0;
  char* bytes() { return reinterpret_cast<char*>(words.data()); }
};

// Zeroed room behind each payload for Cyclone's overrun (below): without it, a byte-swapped
// short payload corrupted this process's heap (ASan caught it only when freeing, later).
constexpr std::size_t kSlackWords = 16;  // 128 bytes; an Imu overruns by 36 at most

Payload copyOf(const void* data, std::size_t size) {
  Payload p;
  p.words.resize(size / 8 + 1 + kSlackWords);
  p.size = static_cast<std::uint32_t>(size);
  std::memcpy(p.bytes(), data, size);
  return p;
}

// Cyclone's decoding of one payload into `sample` (zeroed, freed by the caller), or false when
// it would drop the sample.
bool decode(Payload& p, bool bswap, std::uint32_t xcdr, const dds_topic_descriptor_t& type,
            void* sample) {
  std::uint32_t offset = 0;
  if (!dds_stream_normalize_data(p.bytes(), &offset, p.size, bswap, xcdr, type.m_ops)) return false;
  // Cyclone 0.10.2 bounds-checks an 8-byte value of an XCDR2 payload as 4 bytes: it accepts a
  // GaitCommand or an Imu up to 4 bytes short per double at its end (offset past size); its read
  // then runs past the buffer, and a big-endian payload's byte swap writes past it (found here;
  // corpus/command_cdr/imu_xcdr2_short, imu_be_xcdr2_short). The daemon cannot stop Cyclone
  // from doing so; this target skips such payloads so that fuzzing goes on past it.
  if (offset > p.size) return false;
  dds_istream_t is;
  dds_istream_init(&is, p.size, p.bytes(), xcdr);
  dds_stream_read(&is, static_cast<char*>(sample), type.m_ops);
  dds_istream_fini(&is);
  return true;
}

std::vector<char> encode(const void* sample, std::uint32_t xcdr,
                         const dds_topic_descriptor_t& type) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, xcdr);
  dds_stream_write(&os, static_cast<const char*>(sample), type.m_ops);
  std::vector<char> bytes(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return bytes;
}

// A decoded sample of type T, freed on scope exit.
template <class T>
struct Decoded {
  T value{};
  ~Decoded() { dds_stream_free_sample(&value, MessageTraits<T>::descriptor()->m_ops); }
};

template <class T>
bool roundTrip(Payload& p, bool bswap, std::uint32_t xcdr, Decoded<T>& out) {
  const dds_topic_descriptor_t& type = *MessageTraits<T>::descriptor();
  if (!decode(p, bswap, xcdr, type, &out.value)) return false;
  const std::vector<char> once = encode(&out.value, xcdr, type);
  Payload again = copyOf(once.data(), once.size());
  Decoded<T> second;
  require(decode(again, false, xcdr, type, &second.value));  // written native-endian
  require(encode(&second.value, xcdr, type) == once);
  return true;
}

// What the daemon's estimator computes first from a reading it accepts (StateEstimator::step:
// the orientation as a rotation, the specific force in the world frame) must be finite.
void imuReading(const msg::Imu& imu) {
  const std::optional<ImuSample> s = usable_imu_sample(imu);
  if (!s) return;
  const auto& q = s->orientation_wxyz;
  const Eigen::Matrix3d R =
      Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  require(R.allFinite());
  require((R * Eigen::Vector3d(s->linear_acceleration.data()) - Eigen::Vector3d(0, 0, 9.81))
              .allFinite());
  require((R * Eigen::Vector3d(s->angular_velocity.data())).allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5) return 0;
  const std::uint8_t topic = data[0] % 4;
  const std::uint16_t id = static_cast<std::uint16_t>(data[1] << 8 | data[2]);
  if (id != 0x0000 && id != 0x0001 && id != 0x0006 && id != 0x0007) return 0;  // not plain CDR
  const bool little = (id & 1) != 0;
  const bool bswap = little != (std::endian::native == std::endian::little);
  const std::uint32_t xcdr = id >= 0x0006 ? CDR_ENC_VERSION_2 : CDR_ENC_VERSION_1;
  Payload payload = copyOf(data + 5, size - 5);  // data[3..4]: the options, unused

  fuzz::CheckedFilter filter(CommandLimits{}, GaitParameters{});
  switch (topic) {
    case 0: {
      Decoded<msg::Twist> twist;
      if (roundTrip(payload, bswap, xcdr, twist)) filter.velocity(to_request(twist.value));
      break;
    }
    case 1: {
      Decoded<msg::GaitCommand> command;
      if (roundTrip(payload, bswap, xcdr, command)) filter.gait(to_request(command.value));
      break;
    }
    case 2: {
      Decoded<msg::EStop> estop;
      if (roundTrip(payload, bswap, xcdr, estop)) {
        require(estop.value.reason != nullptr);  // strings always decode to a C string
        filter.estop(estop.value.engage);
      }
      break;
    }
    default: {
      Decoded<msg::Imu> imu;
      if (roundTrip(payload, bswap, xcdr, imu)) imuReading(imu.value);
      break;
    }
  }
  return 0;
}
