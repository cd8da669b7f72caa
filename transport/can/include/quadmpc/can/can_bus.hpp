#pragma once
// A CAN bus endpoint, opened from a spec string:
//
//   "can0", "vcan1", ...        SocketCAN raw socket (Linux with CAN support)
//   "udp://127.0.0.1:PORT"      frames as UDP datagrams on loopback: a development transport
//                               for machines without CAN in the kernel (CI, containers).
//
// Opening and configuring throw CanOpenError. After that, send() and receive() are noexcept,
// non-blocking and allocation-free, and report problems as BusStatus values, so the 1 kHz
// control thread can call them directly with preallocated frame arrays.
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "quadmpc/can/frame.hpp"

namespace quadmpc::can {

class CanOpenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class BusStatus : std::uint8_t {
  kOk = 0,
  kQueueFull,     // the transmit queue is full (ENOBUFS/EAGAIN); the rest was not sent
  kInvalidFrame,  // a frame this bus cannot carry (e.g. FD on a classic bus); not sent
  kIoError,       // any other OS error; os_errno has it
};
std::string_view to_string(BusStatus status);

struct SendResult {
  std::size_t sent = 0;  // frames handed to the kernel, in order, before any failure
  BusStatus status = BusStatus::kOk;
  int os_errno = 0;
};

struct ReceiveResult {
  std::size_t received = 0;  // frames written to the front of the output span
  BusStatus status = BusStatus::kOk;
  int os_errno = 0;
};

// Totals since open. Error-frame counts come from the controller (SocketCAN only).
struct BusStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t send_queue_full = 0;  // send() calls that stopped on a full queue
  std::uint64_t send_errors = 0;      // other send failures
  std::uint64_t receive_errors = 0;
  std::uint64_t error_frames = 0;  // every error frame seen
  std::uint64_t bus_off = 0;
  std::uint64_t error_passive = 0;
  std::uint64_t error_warning = 0;
  std::uint64_t arbitration_lost = 0;
  std::uint64_t controller_overflow = 0;  // RX/TX buffer overflow reported by the controller
  std::uint64_t dropped_by_kernel = 0;    // socket receive-queue drops (SO_RXQ_OVFL)
  std::uint64_t malformed = 0;            // datagrams that were not frames (udp only)
};

struct BusOptions {
  // Identifiers to receive (standard IDs); empty receives everything.
  std::vector<std::uint32_t> receive_ids;
  // Extended (29-bit) identifiers to receive as well when receive_ids filters.
  std::vector<std::uint32_t> receive_extended_ids;
  // The socket's receive buffer in bytes (0: the system's default). A listener that may fall
  // behind its sender for a while (a log replay on a loaded host) needs room to catch up: the
  // kernel drops what does not fit.
  int receive_buffer_bytes = 0;
  // Hand error frames to the caller too (they are always counted in BusStats).
  bool deliver_error_frames = false;
  // Accept and send CAN FD frames.
  bool fd_frames = false;
  // udp:// only: open as the port's hub or fail (CanOpenError). Without it, an endpoint that
  // finds its port taken joins whoever holds it, which is right for a daemon joining its
  // simulator but lets a simulator that lost a race for a port join a stranger's bus.
  bool udp_hub_only = false;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Sends frames in order until one fails; never blocks.
  virtual SendResult send(std::span<const CanFrame> frames) noexcept = 0;
  // Moves up to out.size() pending frames into out; returns at once when none is pending.
  virtual ReceiveResult receive(std::span<CanFrame> out) noexcept = 0;
  // Blocks up to timeout_ms for a frame to arrive (for tools and tests, not the control loop).
  // True when receive() has something to return.
  virtual bool wait_readable(int timeout_ms) noexcept = 0;

  virtual const BusStats& stats() const noexcept = 0;
  virtual std::string_view spec() const noexcept = 0;
  // The file descriptor, for callers that poll several buses.
  virtual int native_handle() const noexcept = 0;
};

// Opens a bus from its spec (see the top of this file). Throws CanOpenError with a message
// naming the interface and the reason.
std::unique_ptr<CanBus> open_can_bus(std::string_view spec, const BusOptions& options = {});

// Opens a SocketCAN raw socket on interface (e.g. "vcan0").
std::unique_ptr<CanBus> open_socketcan_bus(std::string_view interface, const BusOptions& options);
// Opens the udp development transport. The first endpoint on a port becomes its hub: it binds
// the port, and forwards each frame from one endpoint to all the others when it receives.
// Every endpoint sees the frames of all others but not its own, as on a CAN bus.
std::unique_ptr<CanBus> open_udp_bus(std::string_view spec, const BusOptions& options);

}  // namespace quadmpc::can
