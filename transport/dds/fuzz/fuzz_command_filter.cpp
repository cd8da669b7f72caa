// libFuzzer target: the daemon's command validation (CommandFilter) on decoded samples: the
// fields of geometry_msgs/Twist and quadmpc_msgs/GaitCommand, e-stops and the passing of time,
// in any order, under limits that are themselves fuzzed (the filter must refuse bad limits
// with std::invalid_argument). The invariants are CheckedFilter's.
//
// Each number is one input byte: below 200 a multiple of the default limit it stands for (so
// that values near and across the limits are common), above it a special value (NaN, ±inf,
// ±0, huge, tiny, denormal); byte 255 takes the next 8 bytes as a raw double.
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "checked_filter.hpp"

using namespace quadmpc::dds;

namespace {

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return at_ >= size_; }
  std::uint8_t byte() { return at_ < size_ ? data_[at_++] : 0; }

  double number(double scale) {
    static constexpr double kSpecial[] = {std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::infinity(),
                                          -std::numeric_limits<double>::infinity(),
                                          0.0,
                                          -0.0,
                                          1e308,
                                          -1e308,
                                          std::numeric_limits<double>::max(),
                                          std::numeric_limits<double>::lowest(),
                                          std::numeric_limits<double>::denorm_min(),
                                          -std::numeric_limits<double>::denorm_min(),
                                          std::numeric_limits<double>::min(),
                                          1e-300,
                                          1e9,
                                          -1e9,
                                          1.0,
                                          -1.0,
                                          0.5,
                                          2.0,
                                          1e-9,
                                          -std::numeric_limits<double>::quiet_NaN(),
                                          std::numeric_limits<double>::epsilon()};
    const std::uint8_t b = byte();
    if (b < 200) return scale * (static_cast<double>(b) - 100.0) / 50.0;  // -2 to +2 times
    if (b == 255) {
      double raw = 0.0;
      for (std::size_t i = 0; i < sizeof raw; ++i) {
        const std::uint8_t c = byte();
        std::memcpy(reinterpret_cast<char*>(&raw) + i, &c, 1);
      }
      return raw;
    }
    return kSpecial[(b - 200) % std::size(kSpecial)];
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

// Limits near the defaults unless the input breaks them (each field: keep or fuzz).
CommandLimits limitsFrom(Bytes& in) {
  CommandLimits l;
  if (in.byte() & 0x80) return l;
  double* fields[] = {&l.max_forward_speed, &l.max_lateral_speed, &l.max_yaw_rate,
                      &l.min_step_period,   &l.max_step_period,   &l.min_duty_factor,
                      &l.max_duty_factor,   &l.min_step_height,   &l.max_step_height,
                      &l.min_body_height,   &l.max_body_height,   &l.velocity_timeout_s,
                      &l.velocity_decay_s};
  for (std::size_t i = 0; i < std::size(fields); ++i) {
    if (in.byte() & 1) *fields[i] = std::abs(in.number(*fields[i] == 0.0 ? 1.0 : *fields[i]));
  }
  return l;
}

TwistRequest twistFrom(Bytes& in, const CommandLimits& l) {
  TwistRequest r;
  r.linear[0] = in.number(l.max_forward_speed);
  r.linear[1] = in.number(l.max_lateral_speed);
  r.linear[2] = in.number(1.0);
  r.angular[0] = in.number(1.0);
  r.angular[1] = in.number(1.0);
  r.angular[2] = in.number(l.max_yaw_rate);
  return r;
}

GaitRequest gaitFrom(Bytes& in, const CommandLimits& l) {
  GaitRequest r;
  r.mode = in.byte() % 8;  // 6 modes, and two that are not
  r.gait = in.byte() % 8;
  r.step_period = in.number(l.max_step_period);
  r.duty_factor = in.number(l.max_duty_factor);
  r.step_height = in.number(l.max_step_height);
  r.body_height = in.number(l.max_body_height);
  r.velocity = twistFrom(in, l);
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const CommandLimits limits = limitsFrom(in);
  GaitParameters initial;  // the header's defaults, as a daemon with no gaits: section has
  initial.body_height = (limits.min_body_height + limits.max_body_height) / 2;
  std::optional<fuzz::CheckedFilter> filter;
  try {
    filter.emplace(limits, initial);
  } catch (const std::invalid_argument&) {
    return 0;  // limits or initial parameters the filter refuses (the config loader's job)
  }
  while (!in.empty()) {
    switch (in.byte() % 5) {
      case 0:
        filter->velocity(twistFrom(in, limits));
        break;
      case 1:
        filter->gait(gaitFrom(in, limits));
        break;
      case 2:
        filter->estop(in.byte() & 1);
        break;
      case 3:
        filter->advance(static_cast<std::int64_t>(in.byte()) * 10'000'000);  // up to 2.55 s
        break;
      default:
        filter->advance(static_cast<std::int64_t>(in.byte()) * 100'000);  // a flood: 10 kHz
        break;
    }
  }
  return 0;
}
