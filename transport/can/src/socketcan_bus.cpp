// SocketCAN raw socket: non-blocking, kernel filters for the configured IDs, kernel receive
// timestamps, error frames counted, batched with recvmmsg/sendmmsg. All buffers are members,
// set up once at open, so send() and receive() never allocate.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <ctime>

#include "quadmpc/can/can_bus.hpp"
#include "realtime_to_monotonic.hpp"

namespace quadmpc::can {
namespace {

constexpr std::size_t kBatch = 32;
constexpr std::size_t kControlSize =
    CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t));

std::int64_t to_ns(const timespec& ts) {
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

class SocketCanBus final : public CanBus {
 public:
  SocketCanBus(std::string_view interface, const BusOptions& options)
      : interface_(interface), options_(options) {
    if (interface_.empty() || interface_.size() >= IFNAMSIZ ||
        interface_.find_first_of(" /\t") != std::string::npos) {
      throw CanOpenError("bad CAN interface name '" + interface_ + "'");
    }
    fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd_ < 0) {
      const int err = errno;
      if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT || err == ESOCKTNOSUPPORT) {
        throw CanOpenError(
            "cannot open SocketCAN interface '" + interface_ +
            "': this kernel has no CAN support (socket(PF_CAN): " + std::strerror(err) +
            "); on such machines use the udp://127.0.0.1:PORT development bus");
      }
      fail("socket(PF_CAN)", err);
    }
    ifreq request{};
    std::memcpy(request.ifr_name, interface_.c_str(), interface_.size() + 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &request) < 0) {
      const int err = errno;
      close_fd();
      throw CanOpenError("cannot open SocketCAN interface '" + interface_ +
                         "': no such CAN interface (" + std::strerror(err) + ")");
    }

    if (!options_.receive_ids.empty()) {
      std::vector<can_filter> filters;
      for (std::uint32_t id : options_.receive_ids) {
        // Exact standard-ID data frames: EFF and RTR bits take part in the match and must be 0.
        filters.push_back({id & CAN_SFF_MASK, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
      }
      for (std::uint32_t id : options_.receive_extended_ids) {
        filters.push_back(
            {(id & CAN_EFF_MASK) | CAN_EFF_FLAG, CAN_EFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG});
      }
      set_option(SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                 static_cast<socklen_t>(filters.size() * sizeof(can_filter)), "CAN_RAW_FILTER");
    }
    const can_err_mask_t error_mask = CAN_ERR_MASK;
    set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &error_mask, sizeof error_mask,
               "CAN_RAW_ERR_FILTER");
    if (options_.fd_frames) {
      const int on = 1;
      set_option(SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on, "CAN_RAW_FD_FRAMES");
    }
    if (options_.receive_buffer_bytes > 0) {
      // FORCE goes past net.core.rmem_max (root); the plain option is capped by it.
      const int bytes = options_.receive_buffer_bytes;
      if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0)
        set_option(SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes, "SO_RCVBUF");
    }
    const int on = 1;
    set_option(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on, "SO_TIMESTAMPNS");
    set_option(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on, "SO_RXQ_OVFL");

    sockaddr_can address{};
    address.can_family = AF_CAN;
    address.can_ifindex = request.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
      fail("bind", errno);
    }

    for (std::size_t i = 0; i < kBatch; ++i) {
      rx_iov_[i] = {&rx_frames_[i], sizeof(canfd_frame)};
      tx_iov_[i] = {&tx_frames_[i], sizeof(canfd_frame)};
    }
  }
  ~SocketCanBus() override { close_fd(); }

  SendResult send(std::span<const CanFrame> frames) noexcept override {
    SendResult result;
    while (result.sent < frames.size()) {
      const std::size_t chunk = std::min(kBatch, frames.size() - result.sent);
      std::size_t ready = 0;
      for (; ready < chunk; ++ready) {
        if (!to_kernel(frames[result.sent + ready], tx_frames_[ready], tx_iov_[ready])) break;
        tx_msgs_[ready] = {};
        tx_msgs_[ready].msg_hdr.msg_iov = &tx_iov_[ready];
        tx_msgs_[ready].msg_hdr.msg_iovlen = 1;
      }
      if (ready == 0) {
        // The frames before it went out; this one cannot.
        result.status = BusStatus::kInvalidFrame;
        ++stats_.send_errors;
        return result;
      }
      const std::size_t before = result.sent;
      send_batch(result, ready);
      if (result.status != BusStatus::kOk || result.sent == before) return result;
    }
    return result;
  }

  ReceiveResult receive(std::span<CanFrame> out) noexcept override {
    ReceiveResult result;
    const std::int64_t realtime_to_monotonic = clock_.offset();
    while (result.received < out.size()) {
      const std::size_t want = std::min(kBatch, out.size() - result.received);
      for (std::size_t i = 0; i < want; ++i) {
        rx_msgs_[i] = {};
        rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
        rx_msgs_[i].msg_hdr.msg_iovlen = 1;
        rx_msgs_[i].msg_hdr.msg_control = rx_control_[i].data();
        rx_msgs_[i].msg_hdr.msg_controllen = kControlSize;
      }
      const int n =
          ::recvmmsg(fd_, rx_msgs_.data(), static_cast<unsigned>(want), MSG_DONTWAIT, nullptr);
      if (n < 0) {
        if (errno != EAGAIN && errno != EWOULDBLOCK) {
          result.status = BusStatus::kIoError;
          result.os_errno = errno;
          ++stats_.receive_errors;
        }
        break;
      }
      for (int i = 0; i < n; ++i) {
        CanFrame f;
        if (!from_kernel(static_cast<std::size_t>(i), f, realtime_to_monotonic)) continue;
        if (f.error()) {
          count_error_frame(f);
          if (!options_.deliver_error_frames) continue;
        }
        out[result.received++] = f;
      }
      if (static_cast<std::size_t>(n) < want) break;
    }
    stats_.frames_received += result.received;
    return result;
  }

  bool wait_readable(int timeout_ms) noexcept override {
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, timeout_ms) > 0 && (p.revents & POLLIN);
  }

  const BusStats& stats() const noexcept override { return stats_; }
  std::string_view spec() const noexcept override { return interface_; }
  int native_handle() const noexcept override { return fd_; }

 private:
  detail::RealtimeToMonotonic clock_;
  void close_fd() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  [[noreturn]] void fail(const char* what, int err) {
    close_fd();
    throw CanOpenError("cannot open SocketCAN interface '" + interface_ + "': " + what + ": " +
                       std::strerror(err));
  }
  void set_option(int level, int name, const void* value, socklen_t size, const char* what) {
    if (::setsockopt(fd_, level, name, value, size) < 0) fail(what, errno);
  }

  // One sendmmsg; a short count leaves the rest to the next pass, which then sees the errno.
  void send_batch(SendResult& result, std::size_t count) {
    const int n = ::sendmmsg(fd_, tx_msgs_.data(), static_cast<unsigned>(count), MSG_DONTWAIT);
    if (n < 0) {
      result.os_errno = errno;
      if (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK) {
        result.status = BusStatus::kQueueFull;
        ++stats_.send_queue_full;
      } else {
        result.status = BusStatus::kIoError;
        ++stats_.send_errors;
      }
      return;
    }
    result.sent += static_cast<std::size_t>(n);
    stats_.frames_sent += static_cast<std::uint64_t>(n);
  }

  bool to_kernel(const CanFrame& f, canfd_frame& k, iovec& iov) const {
    if (f.error()) return false;
    if (f.fd() && (!options_.fd_frames || !is_valid_fd_length(f.len) || f.remote())) return false;
    if (!f.fd() && f.len > kClassicMaxLen) return false;
    if (f.id > (f.extended() ? kExtendedIdMask : kStandardIdMask)) return false;
    k = {};
    k.can_id = f.id;
    if (f.extended()) k.can_id |= CAN_EFF_FLAG;
    if (f.remote()) k.can_id |= CAN_RTR_FLAG;
    k.len = f.len;
    if (f.fd()) {
      if (f.flags & kFrameFdBrs) k.flags |= CANFD_BRS;
      if (f.flags & kFrameFdEsi) k.flags |= CANFD_ESI;
    }
    if (!f.remote()) std::memcpy(k.data, f.data.data(), f.len);
    iov.iov_len = f.fd() ? CANFD_MTU : CAN_MTU;
    return true;
  }

  bool from_kernel(std::size_t i, CanFrame& f, std::int64_t realtime_to_monotonic) {
    const canfd_frame& k = rx_frames_[i];
    const unsigned bytes = rx_msgs_[i].msg_len;
    if (bytes != CAN_MTU && bytes != CANFD_MTU) return false;
    f = CanFrame{};
    if (k.can_id & CAN_ERR_FLAG) {
      f.flags |= kFrameError;
      f.id = k.can_id & CAN_ERR_MASK;
    } else if (k.can_id & CAN_EFF_FLAG) {
      f.flags |= kFrameExtended;
      f.id = k.can_id & CAN_EFF_MASK;
    } else {
      f.id = k.can_id & CAN_SFF_MASK;
    }
    if (k.can_id & CAN_RTR_FLAG) f.flags |= kFrameRemote;
    if (bytes == CANFD_MTU) {
      f.flags |= kFrameFd;
      if (k.flags & CANFD_BRS) f.flags |= kFrameFdBrs;
      if (k.flags & CANFD_ESI) f.flags |= kFrameFdEsi;
    }
    f.len = std::min<std::uint8_t>(k.len, bytes == CANFD_MTU ? kFdMaxLen : kClassicMaxLen);
    std::memcpy(f.data.data(), k.data, f.len);
    msghdr& h = rx_msgs_[i].msg_hdr;
    for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        f.timestamp_ns = to_ns(ts) + realtime_to_monotonic;
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;
        std::memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
        stats_.dropped_by_kernel = dropped;
      }
    }
    return true;
  }

  void count_error_frame(const CanFrame& f) {
    ++stats_.error_frames;
    if (f.id & CAN_ERR_BUSOFF) ++stats_.bus_off;
    if (f.id & CAN_ERR_LOSTARB) ++stats_.arbitration_lost;
    if ((f.id & CAN_ERR_CRTL) && f.len >= 2) {
      const std::uint8_t c = f.data[1];
      if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) ++stats_.error_passive;
      if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) ++stats_.error_warning;
      if (c & (CAN_ERR_CRTL_RX_OVERFLOW | CAN_ERR_CRTL_TX_OVERFLOW)) ++stats_.controller_overflow;
    }
  }

  std::string interface_;
  BusOptions options_;
  int fd_ = -1;
  BusStats stats_;
  std::array<canfd_frame, kBatch> rx_frames_{};
  std::array<iovec, kBatch> rx_iov_{};
  std::array<mmsghdr, kBatch> rx_msgs_{};
  std::array<std::array<std::uint8_t, kControlSize>, kBatch> rx_control_{};
  std::array<canfd_frame, kBatch> tx_frames_{};
  std::array<iovec, kBatch> tx_iov_{};
  std::array<mmsghdr, kBatch> tx_msgs_{};
};

}  // namespace

std::unique_ptr<CanBus> open_socketcan_bus(std::string_view interface, const BusOptions& options) {
  return std::make_unique<SocketCanBus>(interface, options);
}

}  // namespace quadmpc::can
