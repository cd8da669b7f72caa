// The udp:// development transport. One endpoint per port is the hub (the first to bind it);
// the others are clients that talk only to the hub. The hub delivers every client's frames to
// itself and forwards them to the other clients, so all endpoints share one "bus".
//
// Datagram: 16-byte header ("QCAN", version, kind, flags, len, id little-endian, 4 reserved)
// followed by the payload. Anything else is counted as malformed and dropped.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <ctime>

#include "quadmpc/can/can_bus.hpp"
#include "realtime_to_monotonic.hpp"

namespace quadmpc::can {
namespace {

constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kKindFrame = 0;
constexpr std::uint8_t kKindHello = 1;
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kMaxDatagram = kHeaderSize + kFdMaxLen;
constexpr std::uint8_t kKnownFlags =
    kFrameExtended | kFrameRemote | kFrameFd | kFrameFdBrs | kFrameFdEsi;
constexpr std::size_t kMaxPeers = 16;
constexpr std::size_t kHubQueue = 512;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

std::size_t encode_datagram(std::uint8_t kind, const CanFrame& f, std::uint8_t* out) {
  std::memset(out, 0, kHeaderSize);
  out[0] = 'Q', out[1] = 'C', out[2] = 'A', out[3] = 'N';
  out[4] = kVersion;
  out[5] = kind;
  out[6] = f.flags;
  out[7] = f.len;
  for (int i = 0; i < 4; ++i) out[8 + i] = static_cast<std::uint8_t>(f.id >> (8 * i));
  const std::size_t payload = f.remote() ? 0 : f.len;
  std::memcpy(out + kHeaderSize, f.data.data(), payload);
  return kHeaderSize + payload;
}

// Returns the kind, or -1 for a malformed datagram.
int decode_datagram(const std::uint8_t* in, std::size_t size, CanFrame& f) {
  if (size < kHeaderSize || std::memcmp(in, "QCAN", 4) != 0 || in[4] != kVersion) return -1;
  const std::uint8_t kind = in[5];
  if (kind == kKindHello) return size == kHeaderSize ? kKindHello : -1;
  if (kind != kKindFrame) return -1;
  f = CanFrame{};
  f.flags = in[6];
  f.len = in[7];
  for (int i = 0; i < 4; ++i) f.id |= std::uint32_t{in[8 + i]} << (8 * i);
  if (f.flags & ~kKnownFlags) return -1;
  if (f.id > (f.extended() ? kExtendedIdMask : kStandardIdMask)) return -1;
  if (f.fd() ? (!is_valid_fd_length(f.len) || f.remote()) : f.len > kClassicMaxLen) return -1;
  if (!f.fd() && (f.flags & (kFrameFdBrs | kFrameFdEsi))) return -1;
  const std::size_t payload = f.remote() ? 0 : f.len;
  if (size != kHeaderSize + payload) return -1;
  std::memcpy(f.data.data(), in + kHeaderSize, payload);
  return kKindFrame;
}

// Kernel arrival time of a datagram, moved onto CLOCK_MONOTONIC; the local clock when the
// kernel gave none.
std::int64_t arrival_ns(msghdr& h, detail::RealtimeToMonotonic& clock) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      return clock.toMonotonic(ts);
    }
  }
  return monotonic_ns();
}

// One datagram with its sender and arrival time; returns its size or -1 (errno set).
ssize_t receive_datagram(int fd, std::uint8_t* buffer, std::size_t size, sockaddr_in& from,
                         std::int64_t& stamp_ns, detail::RealtimeToMonotonic& clock) {
  iovec iov{buffer, size};
  alignas(cmsghdr) std::uint8_t control[CMSG_SPACE(sizeof(timespec))];
  msghdr h{};
  h.msg_name = &from;
  h.msg_namelen = sizeof from;
  h.msg_iov = &iov;
  h.msg_iovlen = 1;
  h.msg_control = control;
  h.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(fd, &h, MSG_DONTWAIT);
  if (n >= 0) stamp_ns = arrival_ns(h, clock);
  return n;
}

bool same_address(const sockaddr_in& a, const sockaddr_in& b) {
  return a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
}

std::uint16_t parse_port(std::string_view spec) {
  constexpr std::string_view kPrefix = "udp://127.0.0.1:";
  if (!spec.starts_with(kPrefix)) {
    throw CanOpenError("bad udp bus spec '" + std::string(spec) +
                       "': expected udp://127.0.0.1:PORT (loopback only)");
  }
  const std::string_view digits = spec.substr(kPrefix.size());
  unsigned port = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
  if (ec != std::errc{} || end != digits.data() + digits.size() || port == 0 || port > 65535) {
    throw CanOpenError("bad udp bus spec '" + std::string(spec) + "': port must be 1..65535");
  }
  return static_cast<std::uint16_t>(port);
}

class UdpBus final : public CanBus {
 public:
  UdpBus(std::string_view spec, const BusOptions& options) : spec_(spec), options_(options) {
    const std::uint16_t port = parse_port(spec);
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd_ < 0) fail("socket");
    const int on = 1;
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0) fail("SO_TIMESTAMPNS");
    if (const int bytes = options.receive_buffer_bytes; bytes > 0) {
      if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0 &&
          ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes) != 0)
        fail("SO_RCVBUF");
    }
    hub_address_.sin_family = AF_INET;
    hub_address_.sin_port = htons(port);
    hub_address_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&hub_address_), sizeof hub_address_) == 0) {
      is_hub_ = true;
      return;
    }
    if (errno != EADDRINUSE || options.udp_hub_only) fail("bind");
    sockaddr_in any{};
    any.sin_family = AF_INET;
    any.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&any), sizeof any) != 0) fail("bind");
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&hub_address_), sizeof hub_address_)) {
      fail("connect");
    }
    std::uint8_t hello[kMaxDatagram];
    const std::size_t n = encode_datagram(kKindHello, CanFrame{}, hello);
    if (::send(fd_, hello, n, 0) < 0) fail("send hello");
  }
  ~UdpBus() override {
    if (fd_ >= 0) ::close(fd_);
  }

  SendResult send(std::span<const CanFrame> frames) noexcept override {
    SendResult result;
    if (is_hub_) pump();
    std::uint8_t buffer[kMaxDatagram];
    for (const CanFrame& f : frames) {
      if (!carriable(f)) {
        result.status = BusStatus::kInvalidFrame;
        ++stats_.send_errors;
        return result;
      }
      const std::size_t n = encode_datagram(kKindFrame, f, buffer);
      const int err = is_hub_ ? send_to_peers(buffer, n, nullptr) : send_to_hub(buffer, n);
      if (err != 0) {
        result.os_errno = err;
        if (err == ENOBUFS || err == EAGAIN) {
          result.status = BusStatus::kQueueFull;
          ++stats_.send_queue_full;
        } else {
          result.status = BusStatus::kIoError;
          ++stats_.send_errors;
        }
        return result;
      }
      ++result.sent;
      ++stats_.frames_sent;
    }
    return result;
  }

  ReceiveResult receive(std::span<CanFrame> out) noexcept override {
    ReceiveResult result;
    if (is_hub_) {
      pump();
      while (result.received < out.size() && queue_count_ > 0) {
        out[result.received++] = queue_[queue_head_];
        queue_head_ = (queue_head_ + 1) % kHubQueue;
        --queue_count_;
      }
    } else {
      while (result.received < out.size()) {
        std::uint8_t buffer[kMaxDatagram + 1];
        sockaddr_in from{};
        std::int64_t stamp = 0;
        const ssize_t n = receive_datagram(fd_, buffer, sizeof buffer, from, stamp, clock_);
        if (n < 0) {
          if (errno != EAGAIN && errno != EWOULDBLOCK) {
            result.status = BusStatus::kIoError;
            result.os_errno = errno;
            ++stats_.receive_errors;
          }
          break;
        }
        CanFrame f;
        const int kind = decode_datagram(buffer, static_cast<std::size_t>(n), f);
        if (kind < 0) {
          ++stats_.malformed;
          continue;
        }
        if (kind != kKindFrame || !wanted(f)) continue;
        f.timestamp_ns = stamp;
        out[result.received++] = f;
      }
    }
    stats_.frames_received += result.received;
    return result;
  }

  bool wait_readable(int timeout_ms) noexcept override {
    if (is_hub_) {
      pump();
      if (queue_count_ > 0) return true;
    }
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    if (!is_hub_) return true;
    pump();
    return queue_count_ > 0;
  }

  const BusStats& stats() const noexcept override { return stats_; }
  std::string_view spec() const noexcept override { return spec_; }
  int native_handle() const noexcept override { return fd_; }

 private:
  [[noreturn]] void fail(const char* what) {
    const int err = errno;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    throw CanOpenError("cannot open CAN bus '" + spec_ + "': " + what + ": " + std::strerror(err));
  }

  bool carriable(const CanFrame& f) const {
    if (f.error()) return false;
    if (f.fd() && (!options_.fd_frames || !is_valid_fd_length(f.len) || f.remote())) return false;
    if (!f.fd() && f.len > kClassicMaxLen) return false;
    return f.id <= (f.extended() ? kExtendedIdMask : kStandardIdMask);
  }

  bool wanted(const CanFrame& f) const {
    if (f.fd() && !options_.fd_frames) return false;
    if (options_.receive_ids.empty()) return true;
    if (f.remote()) return false;
    for (std::uint32_t id : f.extended() ? options_.receive_extended_ids : options_.receive_ids) {
      if (id == f.id) return true;
    }
    return false;
  }

  int send_to_hub(const std::uint8_t* buffer, std::size_t n) {
    if (::send(fd_, buffer, n, MSG_DONTWAIT) < 0) {
      // Nobody on the port yet (the hub went away): like a bus without listeners, not an error.
      if (errno == ECONNREFUSED) return 0;
      return errno;
    }
    return 0;
  }

  // Sends to every registered client except `except`; returns the first hard error.
  int send_to_peers(const std::uint8_t* buffer, std::size_t n, const sockaddr_in* except) {
    int first_error = 0;
    for (std::size_t i = 0; i < peer_count_; ++i) {
      if (except && same_address(peers_[i], *except)) continue;
      const ssize_t r = ::sendto(fd_, buffer, n, MSG_DONTWAIT,
                                 reinterpret_cast<const sockaddr*>(&peers_[i]), sizeof peers_[i]);
      if (r < 0 && errno != ECONNREFUSED && first_error == 0) first_error = errno;
    }
    return first_error;
  }

  void register_peer(const sockaddr_in& from) {
    for (std::size_t i = 0; i < peer_count_; ++i) {
      if (same_address(peers_[i], from)) return;
    }
    if (peer_count_ < kMaxPeers) peers_[peer_count_++] = from;
  }

  // Hub: reads everything pending, registers clients, forwards frames, queues wanted frames.
  void pump() noexcept {
    for (;;) {
      std::uint8_t buffer[kMaxDatagram + 1];
      sockaddr_in from{};
      std::int64_t stamp = 0;
      const ssize_t n = receive_datagram(fd_, buffer, sizeof buffer, from, stamp, clock_);
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK && errno != ECONNREFUSED) {
          ++stats_.receive_errors;
        }
        return;
      }
      CanFrame f;
      const int kind = decode_datagram(buffer, static_cast<std::size_t>(n), f);
      if (kind < 0) {
        ++stats_.malformed;
        continue;
      }
      register_peer(from);
      if (kind != kKindFrame) continue;
      send_to_peers(buffer, static_cast<std::size_t>(n), &from);
      if (!wanted(f)) continue;
      if (queue_count_ == kHubQueue) {
        ++stats_.dropped_by_kernel;
        continue;
      }
      f.timestamp_ns = stamp;
      queue_[(queue_head_ + queue_count_) % kHubQueue] = f;
      ++queue_count_;
    }
  }

  std::string spec_;
  BusOptions options_;
  int fd_ = -1;
  bool is_hub_ = false;
  sockaddr_in hub_address_{};
  std::array<sockaddr_in, kMaxPeers> peers_{};
  std::size_t peer_count_ = 0;
  std::array<CanFrame, kHubQueue> queue_{};
  std::size_t queue_head_ = 0;
  std::size_t queue_count_ = 0;
  BusStats stats_;
  detail::RealtimeToMonotonic clock_;
};

}  // namespace

std::unique_ptr<CanBus> open_udp_bus(std::string_view spec, const BusOptions& options) {
  return std::make_unique<UdpBus>(spec, options);
}

}  // namespace quadmpc::can
