// The non-real-time I/O thread: owns every DDS entity. It feeds the control thread's IMU and
// command mailboxes, drains the telemetry ring and the transition log, publishes status, joint
// states and odometry, and pets the systemd watchdog while the control loop is alive.
#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "quadmpc/daemon/command_log.hpp"
#include "quadmpc/daemon/config_file_watch.hpp"
#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/telemetry_recorder.hpp"
#include "quadmpc/daemon/viewer_publisher.hpp"
#include "quadmpc/dds/command_filter.hpp"
#include "quadmpc/dds/command_input.hpp"
#include "quadmpc/dds/imu_input.hpp"
#include "quadmpc/dds/participant.hpp"
#include "quadmpc/dds/status_writer.hpp"
#include "quadmpc/dds/telemetry_writers.hpp"

namespace quadmpc::daemon {
namespace {

constexpr std::uint32_t kFaultEstop = 1, kFaultMotor = 2, kFaultSolver = 8, kFaultImu = 16,
                        kFaultJointLimit = 64, kFaultOverTemperature = 128;

std::uint32_t faultBit(TransitionReason r) {
  switch (r) {
    case TransitionReason::EStop:
      return kFaultEstop;
    case TransitionReason::MotorError:
    case TransitionReason::MotorTimeout:
      return kFaultMotor;
    case TransitionReason::OverTemperature:
      return kFaultOverTemperature;
    case TransitionReason::JointLimit:
    case TransitionReason::Tilt:
      return kFaultJointLimit;
    case TransitionReason::StalePolicy:
    case TransitionReason::SolverFailure:
      return kFaultSolver;
    case TransitionReason::ImuTimeout:
      return kFaultImu;
    default:
      return 0;
  }
}

std::uint8_t statusMode(SafetyState s, std::uint32_t faults) {
  switch (s) {
    case SafetyState::Off:
      return static_cast<std::uint8_t>(dds::Mode::kPassive);
    case SafetyState::StandUp:
      return static_cast<std::uint8_t>(dds::Mode::kStandUp);
    case SafetyState::Stand:
      return static_cast<std::uint8_t>(dds::Mode::kStand);
    case SafetyState::Locomote:
      return static_cast<std::uint8_t>(dds::Mode::kLocomote);
    case SafetyState::SitDown:
      return static_cast<std::uint8_t>(dds::Mode::kSitDown);
    case SafetyState::Damping:
      return faults ? dds::kStatusModeFault : static_cast<std::uint8_t>(dds::Mode::kDamping);
  }
  return 0;
}

// Solver figures for rt/quadmpc/status: the rate over the last full second and the newest
// solve. (Over one 50 ms status period the rate would read 20 Hz whenever a stall of the host
// left a single solve in it.)
class SolveStats {
 public:
  void add(const SolveRecord& r) {
    last_ = r;
    ++count_;
  }
  void fill(dds::StatusReport& report, std::int64_t now) {
    if (window_start_ == 0) {
      window_start_ = now;
      count_ = 0;
    } else if (now - window_start_ >= 1'000'000'000) {
      rate_ = count_ / ((now - window_start_) * 1e-9);
      window_start_ = now;
      count_ = 0;
    }
    report.solver_rate = rate_;
    report.last_solve_time = last_.solve_ns * 1e-9;
    report.solver_iterations = static_cast<std::uint32_t>(last_.iterations);
    report.solver_cost = last_.cost;
    report.solver_gap_norm = last_.gap_norm;
  }

 private:
  SolveRecord last_;
  std::uint64_t count_ = 0;
  std::int64_t window_start_ = 0;
  double rate_ = 0.0;
};

}  // namespace

void runIoThread(const DaemonConfig& config, const dynamics::Model& model, SharedState& shared,
                 TransitionLog& transitions, const dds::SecurityPlan& security,
                 const std::string& record_dir) {
  const dds_domainid_t domain = config.telemetry.dds_domain >= 0
                                    ? static_cast<dds_domainid_t>(config.telemetry.dds_domain)
                                    : dds::ros_domain_id_from_environment();
  dds::Participant participant(domain, security);
  if (security.secure) {
    spdlog::info("DDS Security: enclave {} ({}); only permitted participants are heard",
                 config.security.enclave, security.files.directory);
  } else {
    spdlog::warn(
        "DDS Security off: any participant on the network may command this robot (see "
        "tools/keys/README.md)");
  }
  dds::GaitParameters initial;
  initial.step_period = config.gaits.step_period;
  initial.duty_factor = config.gaits.duty_factor;
  initial.step_height = config.gaits.step_height;
  initial.body_height = config.gaits.body_height;
  dds::CommandFilter filter(config.commands, initial);
  dds::CommandInput commands(participant, filter);
  dds::ImuInput imu(participant);
  dds::StatusWriter status(participant);
  dds::JointStateWriter joints(participant, model.joint_names);
  ViewerPublisher viewer(participant, config, model);
  dds::OdometryWriter odom(participant, "odom", viewer.baseFrame());
  shared.commands.publish(filter.snapshot());
  shared.solver_commands.publish(filter.snapshot());
  shared.io_ready.store(true);
  spdlog::info("DDS domain {}: reading rt/cmd_vel, rt/quadmpc/gait_cmd, rt/quadmpc/estop, {}",
               domain, config.imu.topic);

  dds::StatusReport report;
  for (int j = 0; j < kNumJoints; ++j) report.motors.push_back({model.joint_names[j], 0, 0, 0, 0});
  for (const auto& b : config.motors.buses) report.buses.push_back({b.name, 0, 0, 0, 0, 0, 0});

  const auto period = [](double hz) { return static_cast<std::int64_t>(1e9 / hz); };
  const std::int64_t joint_period = period(config.telemetry.joint_states_rate_hz);
  const std::int64_t status_period = period(config.telemetry.status_rate_hz);
  const std::int64_t odom_period = period(config.telemetry.odometry_rate_hz);
  const std::int64_t tf_period = period(config.telemetry.tf_rate_hz);
  std::int64_t next_joint = 0, next_status = 0, next_odom = 0, next_watchdog = 0, next_tf = 0;
  std::int64_t last_imu = dds::monotonic_now_ns();
  bool imu_missing_logged = false;
  bool replay_wait_logged = false;
  // The bus frames dropped so far as last logged, and when: dropped replies at most once a
  // second per bus; frames of other devices (normal on a shared bus) once a minute.
  std::array<BusSnapshot, kMaxBuses> frames_logged{};
  std::int64_t next_frames_log = 0;
  std::array<std::int64_t, kMaxBuses> next_foreign_log{};
  std::uint64_t last_heartbeat = 0;
  std::uint64_t seen_sequence = filter.snapshot().sequence;
  std::uint32_t faults = 0;
  TelemetryRecord latest;
  bool have_record = false;
  ControlSnapshot control;
  std::uint64_t dropped_logged = 0;
  std::array<double, kNumJoints> q{}, dq{}, tau{};
  SolveStats solves;
  std::uint64_t solves_dropped_logged = 0;
  std::uint64_t rested_logged = 0;    // the solver's duty-cycle delays last logged
  int parallel_riccati_logged = -1;   // the backward pass's mode in the last solve record
  std::uint64_t plans_published = 0;  // plan previews taken and published
  std::unique_ptr<TelemetryRecorder> recorder;
  if (!record_dir.empty()) {
    recorder = std::make_unique<TelemetryRecorder>(record_dir);
    spdlog::info("recording telemetry to {}/control.csv and solves.csv", record_dir);
  }

  ConfigFileWatch config_watch(config.path);
  CommandLog command_log;
  auto next_config_check = std::chrono::steady_clock::now();
  while (!shared.stopped.load()) {
    if (std::chrono::steady_clock::now() >= next_config_check) {
      next_config_check += std::chrono::seconds(1);
      if (const std::string m = config_watch.poll(); !m.empty()) spdlog::warn("config: {}", m);
    }
    const std::int64_t now = dds::monotonic_now_ns();
    commands.poll(now);
    if (filter.snapshot().sequence != seen_sequence) {
      seen_sequence = filter.snapshot().sequence;
      const auto& c = filter.snapshot();
      if (const auto line = command_log.accepted(c, now)) spdlog::info("{}", *line);
      shared.commands.publish(c);
      shared.solver_commands.publish(c);
    }
    if (const auto line = command_log.poll(now)) spdlog::info("{}", *line);
    if (const auto sample = imu.poll()) {
      ImuMail& m = shared.imu.writeSlot();
      m.stamp_ns = now;
      m.sample.orientation =
          Eigen::Quaterniond(sample->orientation_wxyz[0], sample->orientation_wxyz[1],
                             sample->orientation_wxyz[2], sample->orientation_wxyz[3]);
      m.sample.gyro = Eigen::Vector3d(sample->angular_velocity.data());
      m.sample.accel = Eigen::Vector3d(sample->linear_acceleration.data());
      shared.imu.publish();
      last_imu = now;
      imu_missing_logged = false;
    } else if (!imu_missing_logged && now - last_imu > config.imu.timeout_s * 1e9) {
      spdlog::warn("no IMU sample on {} for {:.0f} ms", config.imu.topic, (now - last_imu) / 1e6);
      imu_missing_logged = true;
    }

    transitions.drain([&](const TransitionRecord& r) {
      if (r.reason == TransitionReason::Refused) {
        spdlog::warn("safety: {} refused: {}", toString(r.from), r.text);
        return;
      }
      const std::uint32_t bit = faultBit(r.reason);
      if (r.to == SafetyState::Damping && bit) faults |= bit;
      if (r.to == SafetyState::Off) faults = 0;
      spdlog::log(bit ? spdlog::level::warn : spdlog::level::info, "safety: {} -> {} ({}): {}",
                  toString(r.from), toString(r.to), toString(r.reason), r.text);
    });
    shared.telemetry.drain([&](const TelemetryRecord& r) {
      latest = r;
      have_record = true;
      if (recorder) recorder->tick(r);
    });
    if (recorder && recorder->failed()) {
      spdlog::error("recording stopped: {} (the files keep what was written before)",
                    recorder->failure());
      recorder.reset();
    }
    if (shared.telemetry.dropped() > dropped_logged) {
      spdlog::warn("telemetry ring: {} records dropped",
                   shared.telemetry.dropped() - dropped_logged);
      dropped_logged = shared.telemetry.dropped();
    }
    if (const ControlSnapshot* c = shared.control_status.read()) control = *c;
    if (now >= next_frames_log) {
      next_frames_log = now + 1'000'000'000;
      for (std::size_t b = 0; b < config.motors.buses.size() && b < kMaxBuses; ++b) {
        const BusSnapshot& c = control.buses[b];
        BusSnapshot& l = frames_logged[b];
        const std::string& bus = config.motors.buses[b].name;
        if (c.rejected_replies != l.rejected_replies) {
          spdlog::warn(
              "bus {}: {} motor replies dropped since the last report ({} implausible position "
              "jumps, the rest undecodable or another motor's), {} since start",
              bus, c.rejected_replies - l.rejected_replies,
              c.implausible_jumps - l.implausible_jumps, c.rejected_replies);
          l.rejected_replies = c.rejected_replies;
          l.implausible_jumps = c.implausible_jumps;
        }
        if (c.foreign_frames != l.foreign_frames && now >= next_foreign_log[b]) {
          spdlog::info(
              "bus {}: {} frames on IDs of no motor of ours since the last report ({} "
              "since start): another device on the bus, or a misconfigured motor",
              bus, c.foreign_frames - l.foreign_frames, c.foreign_frames);
          l.foreign_frames = c.foreign_frames;
          next_foreign_log[b] = now + 60'000'000'000;
        }
      }
    }
    if (control.replay_waiting_bus < 0) {
      replay_wait_logged = false;
    } else if (control.replay_wait_ns >= 2'000'000'000 && !replay_wait_logged) {
      // Once per wait: at a log's end this is the normal state, and it lasts.
      replay_wait_logged = true;
      const auto b = static_cast<std::size_t>(control.replay_waiting_bus);
      spdlog::info(
          "replay: waiting {:.1f} s for the log's clock on bus {}: the log ended, or is played "
          "without replay clock frames (quadmpc-canlog clock writes them)",
          control.replay_wait_ns * 1e-9,
          b < config.motors.buses.size() ? config.motors.buses[b].name : std::to_string(b));
    }
    shared.solves.drain([&](const SolveRecord& r) {
      solves.add(r);
      if (recorder) recorder->solve(r);
      if (!r.finite) spdlog::error("solver: non-finite solution (solve {}), not published", r.seq);
      if (r.finite && !r.gains_valid) {
        spdlog::error(
            "solver: no regularization made the backward pass factorize (solve {}, cost {:g}, "
            "gap {:g}): not published, the next plan starts cold",
            r.seq, r.cost, r.gap_norm);
      }
      if (r.parallel_riccati >= 0 && parallel_riccati_logged < 0 &&
          config.solver.parallel_riccati == ParallelRiccatiSetting::kAuto &&
          config.solver.threads > 1) {
        spdlog::info(
            "solver: parallel Riccati auto chose {} (backward pass median {:.0f} us on {} "
            "threads, {:.0f} us serial)",
            r.parallel_riccati == 1 ? "on" : "off", r.parallel_backward_us, config.solver.threads,
            r.serial_backward_us);
      }
      parallel_riccati_logged = r.parallel_riccati;
      // The first, cold solves are slow anyway: a steady overrun shows in the hundreds.
      if (r.rested >= rested_logged + (rested_logged == 0 ? 100 : 1000)) {
        spdlog::warn(
            "solver: solves take more than {:.0f} % of the solver's core; it rests after "
            "each, below {:.0f} Hz ({} solves delayed so far)",
            config.solver.max_duty_cycle * 100.0, config.solver.rate_hz, r.rested);
        rested_logged = r.rested;
      }
    });
    if (shared.solves.dropped() > solves_dropped_logged) {
      spdlog::warn("solve ring: {} records dropped",
                   shared.solves.dropped() - solves_dropped_logged);
      solves_dropped_logged = shared.solves.dropped();
    }

    if (have_record && now >= next_joint) {
      for (int j = 0; j < kNumJoints; ++j) {
        q[j] = latest.q[j];
        dq[j] = latest.dq[j];
        tau[j] = latest.tau_cmd[j];
      }
      joints.publish(latest.t_ns, q, dq, tau);
      next_joint = now + joint_period;
    }
    if (have_record && now >= next_odom) {
      dds::OdometryReport o;
      o.stamp_ns = latest.t_ns;
      for (int i = 0; i < 3; ++i) o.position[i] = latest.base_position[i];
      o.orientation_wxyz = {latest.base_orientation[3], latest.base_orientation[0],
                            latest.base_orientation[1], latest.base_orientation[2]};
      // The telemetry carries the world-frame velocity; rotate it into the base frame.
      const Eigen::Quaterniond qb(o.orientation_wxyz[0], o.orientation_wxyz[1],
                                  o.orientation_wxyz[2], o.orientation_wxyz[3]);
      const Eigen::Vector3d vw(latest.base_velocity[0], latest.base_velocity[1],
                               latest.base_velocity[2]);
      const Eigen::Vector3d vb = qb.normalized().conjugate() * vw;
      o.linear_velocity = {vb.x(), vb.y(), vb.z()};
      odom.publish(o);
      next_odom = now + odom_period;
    }
    if (have_record && now >= next_tf) {
      viewer.publishTransforms(latest);
      next_tf = now + tf_period;
    }
    // read() returns the newest plan every time; publish each one once.
    if (const PlanPreview* plan = shared.plan_preview.read();
        plan != nullptr && shared.plan_preview.taken() != plans_published) {
      plans_published = shared.plan_preview.taken();
      viewer.publishPlan(*plan);
    }
    if (now >= next_status) {
      report.stamp_ns = now;
      report.mode = statusMode(control.state, faults);
      report.fault_mask = faults;
      report.command = filter.snapshot();
      report.last_rejection = filter.last_rejection();
      for (int j = 0; j < kNumJoints; ++j) {
        const auto& m = control.motors[j];
        auto& r = report.motors[j];
        r.status_code = m.status_code;
        r.mos_temperature = m.mos_temperature;
        r.rotor_temperature = m.rotor_temperature;
        r.last_reply_age =
            m.last_reply_ns > 0 ? static_cast<float>((now - m.last_reply_ns) * 1e-9) : INFINITY;
      }
      if (control.ticks > 0) {
        report.loop_lateness_mean = control.lateness_sum_ns * 1e-9 / control.ticks;
        report.loop_compute_mean = control.compute_sum_ns * 1e-9 / control.ticks;
      }
      report.loop_lateness_max = control.lateness_max_ns * 1e-9;
      report.loop_compute_max = control.compute_max_ns * 1e-9;
      report.loop_overruns = control.overruns;
      solves.fill(report, now);
      for (std::size_t b = 0; b < report.buses.size(); ++b) {
        const BusSnapshot& bs = control.buses[b];
        auto& r = report.buses[b];
        r.tx_frames = bs.tx_frames;
        r.rx_frames = bs.rx_frames;
        r.tx_errors = bs.tx_errors;
        r.rx_errors = bs.rx_errors;
        r.bus_off_count = bs.bus_off;
      }
      status.publish(report);
      next_status = now + status_period;
    }
    if (now >= next_watchdog) {
      // The control loop is healthy when its heartbeat moved since the last check.
      const std::uint64_t hb = shared.heartbeat.load(std::memory_order_relaxed);
      if (hb == 0) {
        // The control thread has not started ticking yet.
      } else if (hb != last_heartbeat) {
        sd_notify(0, "WATCHDOG=1");
      } else if (!shared.stop.load()) {
        spdlog::error("control loop stalled: no tick for 100 ms; not petting the watchdog");
      }
      last_heartbeat = hb;
      next_watchdog = now + 100'000'000;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  if (recorder) {
    recorder->flush();
    if (recorder->failed()) spdlog::error("recording: {}", recorder->failure());
  }
  // A last status with the final state (motors disabled) for whoever listens.
  if (const ControlSnapshot* c = shared.control_status.read()) control = *c;
  // And the buses' totals in the log: a soak compares them with the other end's.
  for (std::size_t b = 0; b < config.motors.buses.size() && b < kMaxBuses; ++b) {
    const BusSnapshot& c = control.buses[b];
    spdlog::info(
        "bus {}: {} frames sent, {} received; {} send errors, {} receive errors, {} motor "
        "replies dropped",
        config.motors.buses[b].name, c.tx_frames, c.rx_frames, c.tx_errors, c.rx_errors,
        c.rejected_replies);
  }
  report.stamp_ns = dds::monotonic_now_ns();
  report.mode = statusMode(control.state, faults);
  report.fault_mask = faults;
  status.publish(report);
}

}  // namespace quadmpc::daemon
