#include "lockstep.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/can/can_bus.hpp"
#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/mpc_planner.hpp"
#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/sim/mujoco/terrain.hpp"
#include "quadmpc/sim/sim_config.hpp"
#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

constexpr std::int64_t kEpochNs = 1'000'000'000;  // tick times start here (0 means "never")

std::uint64_t framesSent(daemon::ControlLoop& loop) {
  std::uint64_t n = 0;
  for (std::size_t b = 0; b < loop.busCount(); ++b) n += loop.bus(b).bus().stats().frames_sent;
  return n;
}

std::uint64_t framesTaken(const sim::Simulation& s) {
  std::uint64_t n = 0;
  for (std::size_t b = 0; b < s.bus_count(); ++b) n += s.bus_counters(b).frames_in;
  return n;
}

// The loopback may deliver a datagram a moment after sendto returns: serve until the simulator
// took every frame the loop sent, less those already given up on (at most 0.2 s a tick). Returns
// the frames given up on this tick. Without the running count, one lost datagram made every
// later tick wait out the limit: a run then crawled at 5 ticks a second.
std::uint64_t serveAll(sim::Simulation& s, std::uint64_t expected) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  s.serve_buses();
  while (framesTaken(s) < expected && std::chrono::steady_clock::now() < give_up) {
    s.serve_buses();
  }
  const std::uint64_t taken = framesTaken(s);
  return taken < expected ? expected - taken : 0;
}

// Holds a block of `count` consecutive UDP ports that no other process holds, from `base` on
// (stepping by `count`), until released just before the simulator binds them as the hub of each
// bus. A udp:// bus that finds its port taken joins that hub as a peer, so two lockstep runs on
// one port traded each other's frames (and one, short of frames, crawled at a tick a second).
class PortBlock {
 public:
  PortBlock(int base, int count) {
    for (int attempt = 0; attempt < 64 && base + count <= 65535; ++attempt, base += count) {
      if (hold(base, count)) {
        base_ = base;
        return;
      }
    }
    throw std::runtime_error("quadmpc-lockstep: no free block of " + std::to_string(count) +
                             " UDP ports");
  }
  ~PortBlock() { release(); }
  PortBlock(const PortBlock&) = delete;
  PortBlock& operator=(const PortBlock&) = delete;
  int base() const { return base_; }
  void release() {
    for (int fd : fds_) ::close(fd);
    fds_.clear();
  }

 private:
  bool hold(int base, int count) {
    release();
    for (int p = base; p < base + count; ++p) {
      const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
      if (fd < 0) return false;
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(p));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        release();
        return false;
      }
      fds_.push_back(fd);
    }
    return true;
  }
  int base_ = 0;
  std::vector<int> fds_;
};

// The simulator as the hub of every bus, on consecutive udp:// ports from `base` on. The
// PortBlock probe skips ports in use; the simulator then binds them hub-only, so a port another
// process took between the probe and the bind (loading the scene takes a while) fails the bind
// and the next block is tried, instead of joining that process's bus: a run that did so lost
// every frame, waited out serveAll's limit each tick and ran for an hour.
std::unique_ptr<sim::Simulation> openSimulation(const Options& options, int base,
                                                std::vector<std::string>& buses) {
  const daemon::DaemonConfig as_given =
      daemon::loadDaemonConfig(options.config, {}, options.settings);
  const int count = static_cast<int>(as_given.motors.buses.size());
  for (int attempt = 0;; ++attempt, base += count) {
    PortBlock ports(base, count);
    base = ports.base();
    buses.clear();
    for (int b = 0; b < count; ++b) {
      buses.push_back(as_given.motors.buses[static_cast<std::size_t>(b)].name +
                      "=udp://127.0.0.1:" + std::to_string(base + b));
    }
    sim::SimConfig sim_config = sim::load_sim_config(options.config);
    sim::apply_bus_overrides(sim_config, buses);
    if (!options.terrain.empty()) sim_config.simulator.terrain = options.terrain;
    if (!std::isnan(options.friction)) sim_config.simulator.friction = options.friction;
    sim_config.simulator.udp_hub_only = true;
    ports.release();
    try {
      return std::make_unique<sim::Simulation>(sim_config);
    } catch (const can::CanOpenError& e) {
      if (attempt >= 16) throw;
      std::fprintf(stderr, "quadmpc-lockstep: %s; trying the next ports\n", e.what());
    }
  }
}

}  // namespace

RobotSize robotSize(const Options& options) {
  const daemon::DaemonConfig config =
      daemon::loadDaemonConfig(options.config, {}, options.settings);
  const dynamics::Model model = daemon::buildRobotModel(config);
  return {dynamics::totalMass(model), config.robot.standing_height, model.gravity.norm(),
          config.gaits.max_speed};
}

Result run(const Options& options, const std::function<void(const Sample&)>& progress) {
  std::vector<std::string> buses;
  const std::unique_ptr<sim::Simulation> owned_simulation =
      openSimulation(options, options.udp_port_base, buses);
  sim::Simulation& simulation = *owned_simulation;
  const sim::Terrain terrain = sim::makeTerrain(simulation.config().simulator.terrain);
  const daemon::DaemonConfig config =
      daemon::loadDaemonConfig(options.config, buses, options.settings);
  const auto model = std::make_shared<const dynamics::Model>(daemon::buildRobotModel(config));

  auto shared = std::make_unique<daemon::SharedState>();
  daemon::ControlLoop loop(config, *model, *shared);
  daemon::MpcPlanner planner(model, config);

  dds::CommandSnapshot command;
  command.gait.mode = dds::Mode::kPassive;
  command.gait.step_height = config.gaits.step_height;
  command.gait.body_height = config.gaits.body_height;
  command.gait.step_period = config.gaits.step_period;
  command.gait.duty_factor = config.gaits.duty_factor;
  command.velocity_timeout_s = 1e9;  // scripted commands hold until the next event
  shared->commands.publish(command);

  Result result;
  std::uint64_t& lost_frames = result.lost_frames;
  int starved_ticks = 0;  // consecutive ticks whose frames never reached the simulator
  result.duration = options.duration;
  result.standing_height = config.robot.standing_height;
  result.mass = dynamics::totalMass(*model);
  result.gravity = model->gravity.norm();
  const double low_height = options.low_height_ratio * config.robot.standing_height;
  const double dt = simulation.timestep();
  const int ticks = static_cast<int>(std::llround(options.duration / dt));
  std::size_t next_event = 0;
  int publish_at = -1;
  double push_until = -1.0;
  const Event* imu_fault = nullptr;  // the IMU fault in force, if any
  double imu_fault_until = 0.0;
  double loss_until = -1.0;            // when a CanLoss event's loss ends (-1: none pending)
  double noise_until = -1.0;           // a CanNoise event's end
  double solver_stalled_until = -1.0;  // a SolverStall event's end
  int rebooting_motor = -1;  // a SilenceMotor event's motor that answers again at reboot_at
  double reboot_at = 0.0;
  daemon::ImuSample last_imu;  // the newest reading sent (a frozen IMU repeats it)
  bool planner_active = false;
  sim::GroundTruth truth;
  dynamics::Data kin(*model);
  Eigen::VectorXd q_truth = Eigen::VectorXd::Zero(model->nq);
  std::array<int, 4> foot_frames{};
  for (int f = 0; f < 4; ++f) foot_frames[f] = model->frameId(config.robot.feet[f]);
  std::vector<int> joint_of_motor;  // model joint index of each motor-table entry
  for (const auto& m : config.motors.motors) {
    for (int j = 0; j < model->nj(); ++j)
      if (model->joint_names[j] == m.joint) joint_of_motor.push_back(j);
  }
  // Once: grown by doubling, an hour's solve times would leave their old buffers behind as
  // freed heap (glibc keeps them), which a soak would read as growth.
  result.solve_s.reserve(static_cast<std::size_t>(ticks / std::max(1, options.solve_every)) + 1);
  std::uint64_t loop_start = 0;  // allocations before this iteration (Options::allocation_count)
  bool loop_counted = false;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    if (options.allocation_count) {
      const std::uint64_t now_count = options.allocation_count();
      if (loop_counted) result.loop_allocations += now_count - loop_start;
      loop_start = now_count;
      loop_counted = t >= options.allocation_warmup_s;
    }
    const std::int64_t now_ns = kEpochNs + static_cast<std::int64_t>(std::llround(t * 1e9));

    // Scripted events.
    while (next_event < options.events.size() && options.events[next_event].t <= t + 1e-9) {
      const Event& e = options.events[next_event++];
      switch (e.kind) {
        case Event::Kind::Command:
          command.gait.mode = e.mode;
          command.gait.gait = e.gait;
          command.velocity = e.velocity;
          command.has_velocity = true;
          command.velocity_stamp_ns = now_ns;
          ++command.sequence;
          shared->commands.publish(command);
          break;
        case Event::Kind::Push:
          simulation.set_trunk_wrench(e.force, Eigen::Vector3d::Zero());
          push_until = t + e.duration;
          break;
        case Event::Kind::SilenceMotor:
          simulation.set_motor_silent(static_cast<std::size_t>(e.motor), true);
          if (e.duration > 0.0) {
            rebooting_motor = e.motor;
            reboot_at = t + e.duration;
          }
          break;
        case Event::Kind::EStop:
          command.estop_latched = true;
          ++command.sequence;
          shared->commands.publish(command);
          break;
        case Event::Kind::ImuFault:
          imu_fault = &e;
          imu_fault_until = t + e.duration;
          break;
        case Event::Kind::SolverStall:
          solver_stalled_until = t + e.duration;
          break;
        case Event::Kind::CanLoss:
          for (std::size_t b = 0; b < simulation.bus_count(); ++b) {
            simulation.set_frame_loss(b, e.loss);
          }
          loss_until = e.duration > 0.0 ? t + e.duration : -1.0;
          break;
        case Event::Kind::CanNoise:
          for (std::size_t b = 0; b < simulation.bus_count(); ++b)
            simulation.set_frame_noise(b, e.noise);
          noise_until = e.duration > 0.0 ? t + e.duration : -1.0;
          break;
      }
    }
    if (rebooting_motor >= 0 && t >= reboot_at) {
      simulation.set_motor_silent(static_cast<std::size_t>(rebooting_motor), false);
      rebooting_motor = -1;
    }
    if (loss_until >= 0.0 && t >= loss_until) {
      for (std::size_t b = 0; b < simulation.bus_count(); ++b) simulation.set_frame_loss(b, 0.0);
      loss_until = -1.0;
    }
    if (noise_until >= 0.0 && t >= noise_until) {
      for (std::size_t b = 0; b < simulation.bus_count(); ++b) simulation.set_frame_noise(b, {});
      noise_until = -1.0;
    }
    if (imu_fault != nullptr && t >= imu_fault_until) imu_fault = nullptr;
    if (push_until >= 0.0 && t >= push_until) {
      simulation.set_trunk_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      push_until = -1.0;
    }

    // Simulator: answer the previous tick's frames, step, IMU.
    const std::uint64_t lost_now = serveAll(simulation, framesSent(loop) - lost_frames);
    lost_frames += lost_now;
    // A lost datagram is rare on loopback; frames lost tick after tick mean the buses go
    // somewhere else, and each such tick waits 200 ms: fail now, not at the test's timeout.
    starved_ticks = lost_now > 0 ? starved_ticks + 1 : 0;
    if (starved_ticks > 25) {
      throw std::runtime_error(
          "quadmpc-lockstep: the simulator got none of the control loop's frames for 25 ticks "
          "(another process on the udp:// ports?): " +
          std::to_string(lost_frames) + " lost");
    }
    const sim::StepOutputs stepped = simulation.step();
    const bool imu_dropped = imu_fault != nullptr && imu_fault->imu == Event::Imu::Dropout;
    if (stepped.imu && !imu_dropped) {
      daemon::ImuMail& m = shared->imu.writeSlot();
      const sim::ImuReading& r = simulation.imu_reading();
      const bool frozen = imu_fault != nullptr && imu_fault->imu == Event::Imu::Freeze;
      if (!frozen) {
        last_imu.orientation = r.orientation;
        last_imu.gyro = r.angular_velocity;
        last_imu.accel = r.linear_acceleration;
      }
      m.sample = last_imu;
      if (imu_fault != nullptr && imu_fault->imu == Event::Imu::Spike) {
        m.sample.gyro.array() += imu_fault->spike;
        m.sample.accel.array() += 10.0 * imu_fault->spike;
      }
      m.stamp_ns = now_ns;
      shared->imu.publish();
    }
    const bool stalled =
        options.stall_every_s > 0.0 && t >= options.stall_from_s &&
        std::fmod(t - options.stall_from_s, options.stall_every_s) < options.stall_s - 1e-9;
    if (stalled) {  // the daemon's CPU is away: the simulator steps on alone
      ++result.stalled_ticks;
      simulation.compute_ground_truth(truth);
      if (truth.position.z() < low_height) ++result.low_ticks;
      continue;
    }
    for (std::size_t b = 0; b < loop.busCount(); ++b) loop.bus(b).bus().wait_readable(2);

    const bool count_allocations = options.allocation_count && t >= options.allocation_warmup_s;
    const std::uint64_t before_tick = count_allocations ? options.allocation_count() : 0;
    loop.tick(now_ns, 0, false);
    if (count_allocations) result.tick_allocations += options.allocation_count() - before_tick;
    loop.transitions().drain([&](const daemon::TransitionRecord& r) {
      result.transitions.push_back(std::to_string((r.t_ns - kEpochNs) * 1e-9) + ": " +
                                   toString(r.from) + " -> " + toString(r.to) + " (" +
                                   toString(r.reason) + "): " + r.text);
      result.transition_names.push_back(std::string(toString(r.from)) + " -> " + toString(r.to) +
                                        " (" + toString(r.reason) + ")");
    });
    shared->telemetry.drain([](const daemon::TelemetryRecord&) {});

    // The solver, on simulated time.
    const bool solver_stalled = t < solver_stalled_until;
    if (publish_at >= 0 && k >= publish_at && !solver_stalled) {  // (a blackout may have passed)
      shared->policy.handoff.publish();
      publish_at = -1;
    }
    const daemon::EstimateSnapshot* estimate = shared->estimates.read();
    const bool active = estimate && daemon::plannerActive(estimate->safety_state);
    if (!active && planner_active) planner.reset();
    planner_active = active;
    if (active && publish_at < 0 && !solver_stalled && k % options.solve_every == 0) {
      daemon::Policy& slot = shared->policy.handoff.writeSlot();
      const std::uint64_t before_plan = count_allocations ? options.allocation_count() : 0;
      const bool ok = planner.plan(*estimate, command, slot);
      if (count_allocations) {
        const std::uint64_t made = options.allocation_count() - before_plan;
        result.plan_allocations += made;
        if (made > 0) ++result.allocating_solves;
      }
      result.solve_s.push_back(planner.stats().solve_s);
      ++result.solves;
      if (ok) {
        publish_at = k + std::max(options.solve_latency, 0);
        if (publish_at == k) {
          shared->policy.handoff.publish();
          publish_at = -1;
        }
      } else {
        ++result.failed_solves;
      }
      shared->policy.solver_failure.store(!ok);  // as the daemon's solver thread does
    }

    // Record.
    simulation.compute_ground_truth(truth);
    Sample s;
    s.t = t;
    s.state = static_cast<int>(loop.state());
    s.contacts = loop.core().lastEvaluation().contacts;
    s.position = truth.position;
    s.ground_z = sim::terrainHeight(terrain, truth.position.x(), truth.position.y());
    s.yaw = dynamics::yawOf(truth.orientation);
    const Eigen::Matrix3d heading =
        Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.velocity = heading.transpose() * truth.linear_velocity;
    s.yaw_rate = (truth.orientation * truth.angular_velocity).z();
    s.tilt = std::acos(std::clamp((truth.orientation * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    if (estimate) {
      s.estimate = estimate->q.head<3>();
      s.estimate_velocity = estimate->v.head<3>();
    }
    s.command = planner.stats().velocity_command;
    const auto& c = loop.lastCommands();
    for (double tau : c.tau_ff) s.max_torque = std::max(s.max_torque, std::abs(tau));
    q_truth.head<3>() = truth.position;
    q_truth.segment<4>(3) = truth.orientation.coeffs();
    const Eigen::VectorXd qj = simulation.joint_positions();
    for (std::size_t m = 0; m < joint_of_motor.size(); ++m) q_truth[7 + joint_of_motor[m]] = qj[m];
    for (std::size_t b = 0; b < loop.busCount(); ++b) {
      can::MotorBus& bus = loop.bus(b);
      for (std::size_t i = 0; i < bus.motor_count(); ++i)
        if (bus.feedback(i).count > 0)
          s.feedback_error = std::max(
              s.feedback_error, std::abs(bus.feedback(i).joint.position - qj[bus.table_index(i)]));
    }
    dynamics::forwardKinematics(*model, kin, q_truth);
    for (int f = 0; f < 4; ++f) {
      s.feet[f] = dynamics::updateFramePlacement(*model, kin, foot_frames[f]).p;
      s.foot_force_z[f] =
          static_cast<std::size_t>(f) < truth.foot_forces.size() ? truth.foot_forces[f].z() : 0.0;
    }
    s.plan_cost = planner.stats().cost;
    s.plan_gap = planner.stats().gap_norm;
    s.plan_iterations = planner.stats().iterations;
    s.plan_violation = planner.stats().constraint_violation;
    s.plan_z_end = planner.solver().xs().back()[2];
    s.plan_gain = planner.solver().K().front().cwiseAbs().maxCoeff();
    if (options.keep_every > 0 && k % options.keep_every == 0) result.samples.push_back(s);
    if (progress && k % options.progress_every == 0) progress(s);
  }
  for (std::size_t b = 0; b < simulation.bus_count(); ++b) {
    const sim::BusCounters& n = simulation.bus_counters(b);
    result.noise_corrupted += n.corrupted;
    result.noise_impostors += n.impostors;
    result.noise_foreign += n.foreign;
  }
  for (std::size_t b = 0; b < loop.busCount(); ++b) {
    const can::MotorBusCounters& mc = loop.bus(b).counters();
    result.rejected_replies += mc.rejected();
    result.implausible_jumps += mc.implausible_jumps;
    result.foreign_frames += mc.foreign_frames;
  }
  return result;
}

double meanFootSlip(const std::vector<Sample>& samples, double contact_force_n, double from_t,
                    int* stances) {
  double total = 0.0;
  int count = 0;
  for (int f = 0; f < 4; ++f) {
    bool in_stance = false;
    double t_down = 0.0, path = 0.0;
    const Sample* previous = nullptr;
    const auto finish = [&](double t_up) {
      if (in_stance && t_up - t_down >= kMinStanceS - 1e-12) {
        total += path;
        ++count;
      }
      in_stance = false;
    };
    for (const Sample& s : samples) {
      if (s.t < from_t - 1e-12) continue;
      const bool contact = s.foot_force_z[f] > contact_force_n;
      if (contact && !in_stance) {
        in_stance = true;
        t_down = s.t;
        path = 0.0;
      } else if (contact) {
        path += (s.feet[f].head<2>() - previous->feet[f].head<2>()).norm();
      } else if (in_stance) {
        finish(previous->t);
      }
      previous = &s;
    }
    if (previous != nullptr) finish(previous->t);
  }
  if (stances != nullptr) *stances = count;
  return count > 0 ? total / count : std::nan("");
}

Summary summarize(const Result& r) {
  Summary out;
  out.standing_height = r.standing_height;
  out.transitions = r.transition_names;
  out.failed_solves = r.failed_solves;
  double t_stand = std::nan("");
  for (const Sample& s : r.samples) {
    if (s.state == static_cast<int>(SafetyState::Stand)) {
      t_stand = s.t;
      break;
    }
  }
  int n = 0;
  out.min_z = out.max_tilt = std::nan("");
  for (const Sample& s : r.samples) {
    if (s.t >= 0.5 * r.duration) {
      out.mean_vx += s.velocity.x();
      out.mean_vy += s.velocity.y();
      out.mean_wz += s.yaw_rate;
      out.mean_est_vx += s.estimate_velocity.x();
      out.mean_z += s.position.z();
      ++n;
    }
    if (s.t >= t_stand) {  // false while t_stand is NaN
      const double above = s.position.z() - s.ground_z;
      out.min_z = std::isnan(out.min_z) ? above : std::min(out.min_z, above);
      out.max_tilt = std::isnan(out.max_tilt) ? s.tilt : std::max(out.max_tilt, s.tilt);
    }
  }
  if (n > 0) {
    out.mean_vx /= n;
    out.mean_vy /= n;
    out.mean_wz /= n;
    out.mean_est_vx /= n;
    out.mean_z /= n;
  }
  if (!r.samples.empty())
    out.distance_x = r.samples.back().position.x() - r.samples.front().position.x();
  const double contact_n = kContactForceRatio * r.mass * r.gravity / 4.0;
  out.foot_slip_mm = std::isnan(t_stand)
                         ? std::nan("")
                         : 1e3 * meanFootSlip(r.samples, contact_n, t_stand, &out.stances);
  std::vector<double> violations;
  for (const Sample& s : r.samples) {
    if (s.t >= t_stand) violations.push_back(s.plan_violation);
  }
  if (!violations.empty()) {
    std::sort(violations.begin(), violations.end());
    out.plan_violation_median = violations[violations.size() / 2];
    out.plan_violation_max = violations.back();
  }
  return out;
}

namespace {
std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  return buffer;
}
std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(c));
      out += buffer;
    } else {
      out += c;
    }
  }
  return out + "\"";
}
}  // namespace

std::string toJson(const Summary& s) {
  std::string out = "{\n";
  const auto field = [&](const char* key, const std::string& value, bool last = false) {
    out += std::string("  \"") + key + "\": " + value + (last ? "\n" : ",\n");
  };
  field("mean_vx", jsonNumber(s.mean_vx));
  field("mean_vy", jsonNumber(s.mean_vy));
  field("mean_wz", jsonNumber(s.mean_wz));
  field("mean_est_vx", jsonNumber(s.mean_est_vx));
  field("mean_z", jsonNumber(s.mean_z));
  field("min_z", jsonNumber(s.min_z));
  field("distance_x", jsonNumber(s.distance_x));
  field("max_tilt", jsonNumber(s.max_tilt));
  field("standing_height", jsonNumber(s.standing_height));
  std::string list = "[";
  for (std::size_t i = 0; i < s.transitions.size(); ++i)
    list += (i ? ", " : "") + jsonString(s.transitions[i]);
  field("transitions", list + "]");
  field("failed_solves", std::to_string(s.failed_solves));
  field("foot_slip_mm", jsonNumber(s.foot_slip_mm));
  field("stances", std::to_string(s.stances));
  field("plan_violation_median", jsonNumber(s.plan_violation_median));
  field("plan_violation_max", jsonNumber(s.plan_violation_max), true);
  return out + "}\n";
}

}  // namespace quadmpc::lockstep
