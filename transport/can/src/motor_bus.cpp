#include "quadmpc/can/motor_bus.hpp"

#include <algorithm>
#include <cmath>

#include "quadmpc/can/replay_clock.hpp"

namespace quadmpc::can {

namespace {
constexpr std::size_t kReceiveBatch = 32;

bool is_cubemars(const MotorConfig& m) {
  return m.reply_format == MitReplyFormat::kCubeMars;
}
}  // namespace

MotorBus::MotorBus(const MotorTable& table, std::size_t bus_index, const std::string& spec_override,
                   const MotorBusOptions& bus_options) {
  if (bus_index >= table.buses.size()) {
    throw MotorConfigError("MotorBus: bus index " + std::to_string(bus_index) + " out of range");
  }
  BusOptions options;
  if (bus_options.replay_clock) options.receive_extended_ids.push_back(kReplayClockId);
  options.receive_buffer_bytes = bus_options.receive_buffer_bytes;
  for (std::size_t i = 0; i < table.motors.size(); ++i) {
    const MotorConfig& m = table.motors[i];
    if (m.bus_index != bus_index) continue;
    motors_.push_back(m);
    table_indices_.push_back(static_cast<int>(i));
    codecs_.emplace_back(m.ranges, m.reply_format);
    joint_velocity_limit_.push_back(m.ranges.velocity / std::max(1e-9, std::abs(m.gear_ratio)));
    // CubeMars motors may share their reply ID: one filter for it is enough.
    if (std::find(options.receive_ids.begin(), options.receive_ids.end(), m.master_id) ==
        options.receive_ids.end()) {
      options.receive_ids.push_back(m.master_id);
    }
  }
  if (motors_.empty()) {
    throw MotorConfigError("MotorBus: bus " + table.buses[bus_index].name + " has no motors");
  }
  slots_.resize(motors_.size());
  tx_.resize(motors_.size());
  tx_motor_.resize(motors_.size());
  commanded_enabled_.assign(motors_.size(), 0);
  rx_.resize(kReceiveBatch);
  bus_ = open_can_bus(spec_override.empty() ? table.buses[bus_index].spec : spec_override, options);
}

SendResult MotorBus::send_commands(std::span<const MitCommand> commands) noexcept {
  if (commands.size() != motors_.size()) return {0, BusStatus::kInvalidFrame, 0};
  for (std::size_t k = 0; k < motors_.size(); ++k) {
    codecs_[k].encode_command(motors_[k].can_id, joint_to_motor(motors_[k], commands[k]), tx_[k]);
  }
  return bus_->send(tx_);
}

SendResult MotorBus::send_special(SpecialCommand command) noexcept {
  std::size_t n = 0;
  for (std::size_t k = 0; k < motors_.size(); ++k) {
    if (!DamiaoMitCodec::has_special(motors_[k].reply_format, command)) continue;
    DamiaoMitCodec::encode_special(motors_[k].can_id, command, tx_[n]);
    tx_motor_[n++] = k;
  }
  const SendResult r = bus_->send(std::span<const CanFrame>(tx_.data(), n));
  // The frames before r.sent went out: their motors are now in the state we asked for.
  if (command == SpecialCommand::kEnable || command == SpecialCommand::kDisable) {
    const std::uint8_t on = command == SpecialCommand::kEnable ? 1 : 0;
    for (std::size_t i = 0; i < r.sent && i < n; ++i) commanded_enabled_[tx_motor_[i]] = on;
  }
  return r;
}

std::size_t MotorBus::poll_feedback(std::int64_t now_ns) noexcept {
  return drain(INT64_MAX, now_ns);
}

std::size_t MotorBus::poll_feedback_to_clock(std::int64_t target_us) noexcept {
  // Before the first clock frame the target is kNoReplayClock (take up to any clock frame), and
  // there is no time yet to check a reply's plausibility against (nor one to scale by 1000).
  return drain(target_us, target_us == kNoReplayClock ? kNoPollTime : target_us * 1000);
}

std::size_t MotorBus::drain(std::int64_t stop_at_clock_us, std::int64_t now_ns) noexcept {
  std::size_t taken = 0;
  bool queue_empty = false;  // the last receive returned less than a full batch
  for (;;) {
    while (rx_next_ < rx_end_) {
      const CanFrame& f = rx_[rx_next_++];
      if (const auto clock = read_replay_clock_frame(f)) {
        replay_clock_us_ = *clock;
        ++counters_.replay_clock_frames;
        if (*clock >= stop_at_clock_us) return taken;
        continue;
      }
      take(f, now_ns, taken);
    }
    if (queue_empty) return taken;
    // Everything received so far is taken: ask the bus for more.
    const ReceiveResult r = bus_->receive(rx_);
    rx_next_ = 0;
    rx_end_ = r.received;
    queue_empty = r.received < rx_.size();
  }
}

void MotorBus::take(const CanFrame& f, std::int64_t now_ns, std::size_t& taken) noexcept {
  std::size_t k = 0;
  while (k < motors_.size() && !is_reply_of(motors_[k], f)) ++k;
  if (k == motors_.size()) {
    // On a CubeMars reply ID of ours, a driver we do not have; otherwise not ours at all.
    bool cubemars_id = false;
    for (const MotorConfig& m : motors_) {
      cubemars_id = cubemars_id || (is_cubemars(m) && f.flags == 0 && f.id == m.master_id);
    }
    ++(cubemars_id ? counters_.unknown_driver_id : counters_.foreign_frames);
    return;
  }
  MitFeedback raw;
  if (codecs_[k].decode_feedback(f, raw) != DecodeError::kNone) {
    ++counters_.bad_feedback;
    return;
  }
  if (raw.id_nibble != (motors_[k].can_id & 0xF)) {
    ++counters_.id_mismatch;
    return;
  }
  // The reply's "no error" says nothing about motor mode: that is what we last sent.
  if (is_cubemars(motors_[k]) && raw.status == MotorStatus::kEnabled &&
      commanded_enabled_[k] == 0) {
    raw.status = MotorStatus::kDisabled;
  }
  const MitFeedback joint = motor_to_joint(motors_[k], raw);
  MotorFeedbackSlot& slot = slots_[k];
  if (now_ns != kNoPollTime && slot.count > 0 && slot.poll_ns != kNoPollTime) {
    const double dt_s =
        static_cast<double>(std::max<std::int64_t>(0, now_ns - slot.poll_ns) + kJumpSlackNs) * 1e-9;
    if (std::abs(joint.position - slot.joint.position) >
        joint_velocity_limit_[k] * dt_s + kJumpSlackRad) {
      ++counters_.implausible_jumps;
      return;
    }
  }
  slot.joint = joint;
  slot.timestamp_ns = f.timestamp_ns;
  slot.poll_ns = now_ns;
  ++slot.count;
  ++taken;
}

}  // namespace quadmpc::can
