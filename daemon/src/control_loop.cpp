// The 1 kHz control thread: absolute deadlines on CLOCK_MONOTONIC, CAN feedback in, one
// ControlCore tick, CAN commands out. No DDS, no logging, no allocation after construction.
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/monotonic_clock.hpp"

namespace quadmpc::daemon {
namespace {

bool isErrorStatus(can::MotorStatus s) {
  return s != can::MotorStatus::kEnabled && s != can::MotorStatus::kDisabled;
}

// What an IMU on a level base at rest reads: the replay's stand-in when no IMU sample arrives,
// so the estimator runs on the legs alone (zero tilt, height and velocity from kinematics).
ImuSample levelImuAtRest(const dynamics::Model& model, const std::string& imu_frame,
                         double gravity) {
  ImuSample s;
  Eigen::Matrix3d R_base_imu = Eigen::Matrix3d::Identity();
  if (!imu_frame.empty() && model.hasFrame(imu_frame))
    R_base_imu = model.frames[model.frameId(imu_frame)].placement.R;
  s.orientation = Eigen::Quaterniond(R_base_imu);
  s.accel = R_base_imu.transpose() * Eigen::Vector3d(0.0, 0.0, gravity);
  return s;
}

}  // namespace

std::string applyThreadScheduling(const ThreadConfig& thread) {
  std::string failed;
  if (thread.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(thread.cpu, &set);
    if (const int e = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); e != 0)
      failed += "CPU affinity " + std::to_string(thread.cpu) + ": " + std::strerror(e) + "; ";
  }
  if (thread.priority > 0) {
    sched_param p{};
    p.sched_priority = thread.priority;
    if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); e != 0)
      failed += "SCHED_FIFO " + std::to_string(thread.priority) + ": " + std::strerror(e) + "; ";
  }
  return failed;
}

ControlLoop::ControlLoop(const DaemonConfig& config, const dynamics::Model& model,
                         SharedState& shared)
    : ControlLoop(config, model, shared, false) {}

ControlLoop::ControlLoop(const DaemonConfig& config, const dynamics::Model& model,
                         SharedState& shared, OnLogClock)
    : ControlLoop(config, model, shared, true) {
  setListenOnly(true);
}

ControlLoop::ControlLoop(const DaemonConfig& config, const dynamics::Model& model,
                         SharedState& shared, bool log_clock)
    : config_(config),
      shared_(shared),
      core_(model, makeControlCoreConfig(config, model), shared.policy.handoff, shared.telemetry) {
  core_.publishEstimatesTo(shared.estimates);
  {
    const StateEstimatorConfig estimator = makeControlCoreConfig(config, model).estimator;
    level_imu_ = levelImuAtRest(model, estimator.imu_frame, estimator.gravity);
  }
  period_ns_ = static_cast<std::int64_t>(std::llround(1e9 / config.control.rate_hz));
  log_clock_ = log_clock;
  can::MotorBusOptions bus_options;
  if (log_clock) {
    bus_options.replay_clock = true;
    // The playback runs ahead while the loop is descheduled; the frames wait for it (a second
    // of a 1 kHz bus with three motors is 7000 frames, about 4 MB of kernel buffers).
    bus_options.receive_buffer_bytes = 8 << 20;
  }
  for (std::size_t b = 0; b < config.motors.buses.size(); ++b)
    buses_.push_back(std::make_unique<can::MotorBus>(config.motors, b, "", bus_options));
  if (buses_.size() > kMaxBuses)
    throw std::invalid_argument("quadmpcd drives at most " + std::to_string(kMaxBuses) + " buses");
  bus_commands_.resize(buses_.size());
  for (std::size_t b = 0; b < buses_.size(); ++b) bus_commands_[b].resize(buses_[b]->motor_count());
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = config.motors.find_joint(model.joint_names[j]);
    for (std::size_t b = 0; b < buses_.size(); ++b)
      for (std::size_t k = 0; k < buses_[b]->motor_count(); ++k)
        if (buses_[b]->table_index(k) == m)
          slots_[j] = {static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(k)};
  }
}

SafetyRequest ControlLoop::requestFrom(const dds::CommandSnapshot& c) {
  // A request is issued once per accepted command (its sequence), mapped by the commanded mode
  // onto what the current state allows.
  if (c.sequence == last_command_seq_) return SafetyRequest::None;
  last_command_seq_ = c.sequence;
  const bool estop_cleared = last_estop_latched_ && !c.estop_latched;
  last_estop_latched_ = c.estop_latched;
  const SafetyState s = core_.safety().state();
  // DAMPING is left only on purpose: a `passive` command or the e-stop being cleared asks for
  // the reset to OFF (granted once the fault is gone and the e-stop is clear). A stream of walk
  // or stand commands, as a joystick sends, must not quietly stand a faulted robot up again.
  if (s == SafetyState::Damping) {
    return c.gait.mode == dds::Mode::kPassive || estop_cleared ? SafetyRequest::Reset
                                                               : SafetyRequest::None;
  }
  switch (c.gait.mode) {
    case dds::Mode::kStand:
      return s == SafetyState::Off ? SafetyRequest::StandUp : SafetyRequest::Stand;
    case dds::Mode::kStandUp:
      return SafetyRequest::StandUp;
    case dds::Mode::kLocomote:
      return s == SafetyState::Off ? SafetyRequest::StandUp : SafetyRequest::Locomote;
    case dds::Mode::kSitDown:
      return SafetyRequest::SitDown;
    case dds::Mode::kPassive:
      return SafetyRequest::Reset;
    case dds::Mode::kDamping:
      return SafetyRequest::None;  // handled as a held e-stop in tick()
  }
  return SafetyRequest::None;
}

void ControlLoop::sendSpecial(can::SpecialCommand command) {
  for (auto& bus : buses_) bus->send_special(command);
}

void ControlLoop::copyBusCounters(ControlSnapshot& out) {
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const can::BusStats& st = buses_[b]->bus().stats();
    BusSnapshot& o = out.buses[b];
    o.tx_frames = st.frames_sent;
    o.rx_frames = st.frames_received;
    o.tx_errors = static_cast<std::uint32_t>(st.send_errors + st.send_queue_full);
    o.rx_errors = static_cast<std::uint32_t>(st.receive_errors + st.error_frames +
                                             st.dropped_by_kernel + st.malformed);
    o.bus_off = static_cast<std::uint32_t>(st.bus_off);
    const can::MotorBusCounters& mc = buses_[b]->counters();
    o.rejected_replies = mc.rejected();
    o.implausible_jumps = mc.implausible_jumps;
    o.foreign_frames = mc.foreign_frames;
  }
}

void ControlLoop::tick(std::int64_t now_ns, std::int64_t lateness_ns, bool shutting_down) {
  // On the log's clock, runOnLogClock has taken exactly the frames before now_ns.
  if (!log_clock_)
    for (auto& bus : buses_) bus->poll_feedback(now_ns);

  ControlInputs& in = inputs_;
  in.now_ns = now_ns;
  in.lateness_ns = lateness_ns;
  bool every_motor_answered = true;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& fb = buses_[slots_[j].bus]->feedback(slots_[j].k);
    in.q[j] = fb.joint.position;
    in.dq[j] = fb.joint.velocity;
    in.measured_tau[j] = fb.joint.torque;
    every_motor_answered = every_motor_answered && fb.count > 0;
    auto& h = in.motors[j];
    // A reply counts from the tick that received it: the health check then runs on the loop's
    // own clock (the same one in lockstep simulation and log replay, where frame stamps are
    // not the loop's time).
    if (fb.timestamp_ns != reply_stamp_[j]) {
      reply_stamp_[j] = fb.timestamp_ns;
      reply_tick_ns_[j] = now_ns;
    }
    h.last_reply_ns = reply_tick_ns_[j];
    h.error_code = isErrorStatus(fb.joint.status) ? static_cast<std::uint8_t>(fb.joint.status) : 0;
    h.temperature_c = std::max(fb.joint.mos_temperature_c, fb.joint.rotor_temperature_c);
    auto& ms = stats_.motors[j];
    ms.status_code = static_cast<std::uint8_t>(fb.joint.status);
    ms.mos_temperature = fb.joint.mos_temperature_c;
    ms.rotor_temperature = fb.joint.rotor_temperature_c;
    ms.last_reply_ns = fb.timestamp_ns;
  }
  if (const ImuMail* imu = shared_.imu.read()) {
    in.imu = imu->sample;
    // A real IMU's noise makes every reading differ in its last bits: a sample identical to the
    // previous new one is a hung driver repeating itself, and does not count as fresh.
    const ImuSample& r = imu->sample;
    if (!have_imu_ || r.gyro != last_new_imu_.gyro || r.accel != last_new_imu_.accel ||
        r.orientation.coeffs() != last_new_imu_.orientation.coeffs()) {
      last_new_imu_ = r;
      last_new_imu_ns_ = imu->stamp_ns;
      have_imu_ = true;
    }
    in.imu_silent_ns = std::max<std::int64_t>(0, now_ns - last_new_imu_ns_);
    in.imu_frozen = imu->stamp_ns > last_new_imu_ns_;
  }
  in.request = SafetyRequest::None;
  in.estop = shutting_down;
  if (const dds::CommandSnapshot* c = shared_.commands.read()) {
    in.request = requestFrom(*c);
    in.estop = in.estop || c->estop_latched || c->gait.mode == dds::Mode::kDamping;
  }
  in.solver_failure = shared_.policy.solver_failure.load(std::memory_order_relaxed);
  if (listen_only_) {
    // Replay: no operator and no IMU. The recorded motors' torques confirm the contacts, a
    // level IMU at rest stands in until a sample arrives, and the machine arms itself with one
    // StandUp request once every motor has answered. Without a solver it then stays in
    // STAND_UP, where every fault check is live: faults move it to DAMPING with their reason,
    // as on the robot, and nothing is ever actuated.
    in.use_measured_tau = true;
    in.request = SafetyRequest::None;
    in.estop = false;
    if (!armed_ && every_motor_answered) {
      in.request = SafetyRequest::StandUp;
      armed_ = true;
    }
  }

  const JointCommands& cmd = core_.tick(in);
  last_ = &cmd;
  if (listen_only_) {
    shared_.heartbeat.fetch_add(1, std::memory_order_relaxed);
    return;
  }

  // Enabling and disabling are special frames; the tick that sends one sends no command (the
  // motor answers either with feedback).
  const bool want_enabled = cmd.mode != ActuatorMode::Disabled;
  if (want_enabled != motors_enabled_) {
    sendSpecial(want_enabled ? can::SpecialCommand::kEnable : can::SpecialCommand::kDisable);
    motors_enabled_ = want_enabled;
  } else {
    // While disabled, zero commands keep the feedback (and so the health checks) alive; a
    // disabled motor ignores them.
    for (int j = 0; j < kNumJoints; ++j) {
      can::MitCommand& m = bus_commands_[slots_[j].bus][slots_[j].k];
      m.position = cmd.q_des[j];
      m.velocity = cmd.dq_des[j];
      m.kp = cmd.kp[j];
      m.kd = cmd.kd[j];
      m.torque = cmd.tau_ff[j];
    }
    for (std::size_t b = 0; b < buses_.size(); ++b) buses_[b]->send_commands(bus_commands_[b]);
  }
  shared_.heartbeat.fetch_add(1, std::memory_order_relaxed);
}

void ControlLoop::countTick(std::int64_t t_ns, std::int64_t lateness_ns, std::int64_t compute_ns) {
  stats_.t_ns = t_ns;
  stats_.state = core_.safety().state();
  stats_.lateness_max_ns = std::max(stats_.lateness_max_ns, lateness_ns);
  stats_.lateness_sum_ns += lateness_ns;
  stats_.compute_max_ns = std::max(stats_.compute_max_ns, compute_ns);
  stats_.compute_sum_ns += compute_ns;
  ++stats_.ticks;
  if (stats_.ticks >= 10) {
    copyBusCounters(stats_);
    shared_.control_status.publish(stats_);
    stats_.lateness_max_ns = stats_.lateness_sum_ns = 0;
    stats_.compute_max_ns = stats_.compute_sum_ns = 0;
    stats_.ticks = 0;
  }
}

int ControlLoop::advanceBusClocks(std::int64_t next_us) {
  int behind = -1;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    can::MotorBus& bus = *buses_[b];
    const auto late = [&] {
      return next_us == can::kNoReplayClock ? bus.replay_clock_us() == can::kNoReplayClock
                                            : bus.replay_clock_us() < next_us;
    };
    if (late()) bus.poll_feedback_to_clock(next_us);
    if (late() && behind < 0) behind = static_cast<int>(b);
  }
  return behind;
}

void ControlLoop::runOnLogClock() {
  // The log's time of the next tick, in microseconds (the clock frames' unit); until every bus
  // has sent its first clock frame, none.
  std::int64_t next_us = can::kNoReplayClock;
  const std::int64_t period_us = std::max<std::int64_t>(1, period_ns_ / 1000);
  std::int64_t waiting_since = monotonicNowNs();
  std::int64_t next_wait_report = waiting_since;
  while (!shared_.stop.load(std::memory_order_relaxed)) {
    int behind = advanceBusClocks(next_us);
    if (behind < 0 && next_us == can::kNoReplayClock) {
      // Every bus has its first clock frame: the first tick is at the latest of them.
      for (const auto& bus : buses_) next_us = std::max(next_us, bus->replay_clock_us());
      behind = advanceBusClocks(next_us);
    }
    const std::int64_t wall = monotonicNowNs();
    if (behind < 0) {
      tick(next_us * 1000, 0, false);
      countTick(next_us * 1000, 0, monotonicNowNs() - wall);
      next_us += period_us;
      waiting_since = wall;
      stats_.replay_wait_ns = 0;
      stats_.replay_waiting_bus = -1;
      continue;
    }
    // Waiting for the log: the loop is alive (the I/O thread's watchdog), and says on what.
    shared_.heartbeat.fetch_add(1, std::memory_order_relaxed);
    if (wall >= next_wait_report) {
      stats_.replay_wait_ns = wall - waiting_since;
      stats_.replay_waiting_bus = behind;
      copyBusCounters(stats_);
      shared_.control_status.publish(stats_);
      next_wait_report = wall + 100'000'000;
    }
    sleepUntilNs(wall + 200'000);
  }
}

void ControlLoop::run() {
  if (log_clock_) {
    runOnLogClock();
    stats_.state = core_.safety().state();
    copyBusCounters(stats_);
    shared_.control_status.publish(stats_);
    shared_.stopped.store(true);
    return;
  }
  const std::int64_t start = monotonicNowNs();
  std::int64_t deadline = start + period_ns_;
  std::int64_t stop_at = 0;  // when shutdown damping ends
  for (;;) {
    const timespec ts = toTimespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t woke = monotonicNowNs();
    const std::int64_t lateness = woke - deadline;
    const bool stopping = shared_.stop.load(std::memory_order_relaxed);
    if (stopping && stop_at == 0) {
      // From OFF there is nothing to damp.
      // Listen-only actuates nothing: it stops at once.
      const bool active = core_.safety().state() != SafetyState::Off && !listen_only_;
      stop_at =
          woke + (active ? static_cast<std::int64_t>(config_.safety.shutdown_damping_s * 1e9) : 0);
    }
    if (stopping && woke >= stop_at) break;
    tick(woke, lateness, stopping);
    const std::int64_t done = monotonicNowNs();
    deadline += period_ns_;
    if (done > deadline) {
      ++stats_.overruns;
      // Skip the missed deadlines rather than bursting to catch up.
      while (deadline < done) deadline += period_ns_;
    }
    countTick(woke, lateness, done - woke);
  }
  // Disable every motor, repeated because a frame may be lost; wait a little between sends.
  for (int i = 0; i < 3 && !listen_only_; ++i) {
    sendSpecial(can::SpecialCommand::kDisable);
    const timespec pause = toTimespec(monotonicNowNs() + 2'000'000);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &pause, nullptr);
    for (auto& bus : buses_) bus->poll_feedback();
  }
  motors_enabled_ = false;
  stats_.state = core_.safety().state();
  copyBusCounters(stats_);  // with the disable frames: the I/O thread reports the final counts
  shared_.control_status.publish(stats_);
  shared_.stopped.store(true);
}

}  // namespace quadmpc::daemon
