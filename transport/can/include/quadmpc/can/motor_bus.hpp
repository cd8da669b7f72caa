#pragma once
// All motors of one bus, as the control thread drives them: one call encodes a command per
// motor (joint units in, motor frames out) and sends them as one batch; another drains the
// feedback into one slot per motor. Built at set-up time from the motor table; after that
// send and poll are noexcept, non-blocking and allocation-free.
#include <climits>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "quadmpc/can/can_bus.hpp"
#include "quadmpc/can/damiao_mit_codec.hpp"
#include "quadmpc/can/motor_table.hpp"

namespace quadmpc::can {

// The caller's time is unknown (poll_feedback without one): no plausibility check.
inline constexpr std::int64_t kNoPollTime = INT64_MIN;

struct MotorFeedbackSlot {
  MitFeedback joint;                   // newest feedback, in joint units
  std::int64_t timestamp_ns = 0;       // its receive time (CLOCK_MONOTONIC), 0 before the first
  std::uint64_t count = 0;             // feedback frames received so far
  std::int64_t poll_ns = kNoPollTime;  // the caller's time of the poll that took it
};

struct MotorBusCounters {
  std::uint64_t foreign_frames = 0;  // frames on the bus for no motor of ours
  std::uint64_t bad_feedback = 0;    // on a master ID but not decodable (length, status)
  std::uint64_t id_mismatch = 0;     // feedback whose ID nibble is not the motor's CAN ID
  // On a CubeMars reply ID of ours, but byte 0 is none of our drivers' IDs (or no byte 0).
  std::uint64_t unknown_driver_id = 0;
  std::uint64_t replay_clock_frames = 0;  // replay clock frames taken (replay_clock.hpp)
  // Decodable replies whose position is farther from the motor's previous one than it can
  // move in the time between them: a corrupted payload that passed the ID and status checks.
  std::uint64_t implausible_jumps = 0;
  // Every reply on one of our IDs that was dropped (the three above it and implausible jumps).
  std::uint64_t rejected() const {
    return bad_feedback + id_mismatch + unknown_driver_id + implausible_jumps;
  }
};

// The slack of the plausibility check: a reply may be this much farther (joint rad) than the
// motor's velocity range allows over the time between two polls, plus two polls' worth of time
// (a reply taken late and the next one early), for quantization and for the reply's own age.
inline constexpr double kJumpSlackRad = 0.05;
inline constexpr std::int64_t kJumpSlackNs = 2'000'000;

struct MotorBusOptions {
  // Take replay clock frames (replay_clock.hpp) too: the bus's kernel filter lets them in.
  bool replay_clock = false;
  // BusOptions::receive_buffer_bytes (0: the system's default).
  int receive_buffer_bytes = 0;
};

// replay_clock_us() before the first clock frame.
inline constexpr std::int64_t kNoReplayClock = INT64_MIN;

// Routing: a DaMiao reply is its motor's by the CAN ID (master_id); CubeMars replies may share
// one CAN ID (0x000 by the AK manual) and are its motor's by byte 0, the driver ID (can_id).
// A bus may carry both kinds (the motor table keeps their feedback IDs apart).
//
// Enabled state: a CubeMars reply has no enabled flag (its error code 0 means only "no error"),
// so for CubeMars motors MotorFeedbackSlot::joint.status is kEnabled or kDisabled by what this
// bus last sent them (enter / exit motor control mode, send_special), and the reply's error
// codes as decoded. DaMiao motors report their own state.
class MotorBus {
 public:
  // Opens bus bus_index of the table (its spec, or spec_override when not empty), with kernel
  // filters for the motors' master IDs. Throws CanOpenError / MotorConfigError.
  MotorBus(const MotorTable& table, std::size_t bus_index, const std::string& spec_override = "",
           const MotorBusOptions& options = {});

  std::size_t motor_count() const noexcept { return motors_.size(); }
  // Index into MotorTable::motors of this bus's k-th motor (the order of the table).
  int table_index(std::size_t k) const noexcept { return table_indices_[k]; }
  const MotorConfig& motor(std::size_t k) const noexcept { return motors_[k]; }

  // commands[k] is for motor k, in joint units; commands.size() must equal motor_count()
  // (otherwise kInvalidFrame, nothing sent). Clamping is counted per motor.
  SendResult send_commands(std::span<const MitCommand> commands) noexcept;
  // The same special frame (enable, disable, ...) to every motor that knows it: clear-error
  // (FF x7 FB, DaMiao's) is not sent to CubeMars motors, whose manual has no such frame and
  // which would read it as a full-scale MIT command. SendResult counts the frames sent.
  SendResult send_special(SpecialCommand command) noexcept;
  // What was last sent to motor k: true after an enable frame went out, false after a disable
  // (and before either). For CubeMars motors this is the status their feedback reports.
  bool commanded_enabled(std::size_t k) const noexcept { return commanded_enabled_[k] != 0; }
  // Drains pending frames into the feedback slots; returns how many feedback frames it took.
  // now_ns is the caller's clock (the control loop's tick time). With it, a reply that jumps
  // farther than its motor can move (its velocity range, joint side, times the time since the
  // previous reply was taken, plus the slack above) is dropped and counted: a corrupted
  // payload must not reach the controller as a position. A motor whose every reply is dropped
  // looks silent, and the motor timeout then damps the robot.
  std::size_t poll_feedback(std::int64_t now_ns = kNoPollTime) noexcept;
  // Replay on the log's time: takes pending frames in order up to and including the first
  // replay clock frame at or after log time target_us, and keeps the frames behind it for the
  // next call. So every frame stamped before a tick's time, and none after, is in the slots
  // when the tick runs. The plausibility check runs on that time. Returns how many feedback
  // frames it took.
  std::size_t poll_feedback_to_clock(std::int64_t target_us) noexcept;
  // The newest replay clock frame's log time, kNoReplayClock before the first.
  std::int64_t replay_clock_us() const noexcept { return replay_clock_us_; }

  const MotorFeedbackSlot& feedback(std::size_t k) const noexcept { return slots_[k]; }
  const ClampCounters& clamp_counters(std::size_t k) const noexcept {
    return codecs_[k].counters();
  }
  const MotorBusCounters& counters() const noexcept { return counters_; }
  CanBus& bus() noexcept { return *bus_; }

 private:
  std::vector<MotorConfig> motors_;
  std::vector<int> table_indices_;
  std::vector<DamiaoMitCodec> codecs_;
  std::vector<MotorFeedbackSlot> slots_;
  std::vector<CanFrame> tx_;
  std::vector<std::size_t> tx_motor_;  // send_special: the motor of each frame in tx_
  std::vector<std::uint8_t> commanded_enabled_;
  std::size_t drain(std::int64_t stop_at_clock_us, std::int64_t now_ns) noexcept;
  void take(const CanFrame& f, std::int64_t now_ns, std::size_t& taken) noexcept;
  std::vector<double> joint_velocity_limit_;  // per motor: its velocity range, joint side

  std::vector<CanFrame> rx_;
  std::size_t rx_next_ = 0, rx_end_ = 0;  // rx_[rx_next_, rx_end_): received, not yet taken
  std::int64_t replay_clock_us_ = kNoReplayClock;
  MotorBusCounters counters_;
  std::unique_ptr<CanBus> bus_;
};

}  // namespace quadmpc::can
