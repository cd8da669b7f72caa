#pragma once
// The daemon's control and MPC path against the MuJoCo robot in lockstep, in one process and
// on simulated time, so that runs are repeatable and independent of the machine's speed:
//
//   every 1 ms:  simulator answers the CAN frames → physics step → IMU → ControlLoop::tick
//                (the daemon's own tick: CAN feedback, estimator, policy evaluation, safety
//                machine, CAN commands over udp://)
//   every solve_every ticks: MpcPlanner::plan on the newest estimate; the policy is published
//                solve_latency ticks later, as if the solve had taken that long.
//
// Optional blackouts stop the daemon's side for a while (Options::stall_*).
//
// What it leaves out of the daemon: the thread timing (wake-up jitter, the real solve time)
// and DDS (IMU samples and commands are handed over in process). The sim-labelled process
// tests cover those with quadmpcd and quadmpc-sim as separate processes.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadmpc/dds/commands.hpp"

namespace quadmpc::lockstep {

// A scripted change at time t (simulated seconds).
struct Event {
  enum class Kind { Command, Push, SilenceMotor, EStop };
  double t = 0.0;
  Kind kind = Kind::Command;
  dds::Mode mode = dds::Mode::kStand;
  dds::Gait gait = dds::Gait::kTrot;
  dds::Velocity velocity;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // Push: world frame, N
  double duration = 0.0;                            // Push: s
  int motor = 0;                                    // SilenceMotor: motor-table index
};

struct Options {
  std::string config = "config/q12.yaml";
  std::vector<std::string> settings;  // quadmpcd --set overrides
  double duration = 5.0;
  int solve_every = 10;   // control ticks between solves (10: 100 Hz)
  int solve_latency = 4;  // control ticks from estimate to published policy
  int udp_port_base = 47101;
  std::vector<Event> events;
  int progress_every = 500;  // ticks between progress() calls
  // Blackouts of the daemon's CPU, as this project's VM host causes them (20–130 ms about
  // twice a second, daemon/README.md): every stall_every_s, for stall_s, neither the control loop
  // nor the solver runs while the simulator goes on (its motors keep their last command).
  double stall_every_s = 0.0;  // 0: none
  double stall_s = 0.0;
  double stall_from_s = 0.0;  // the first blackout
};

// One row per control tick.
struct Sample {
  double t = 0.0;
  int state = 0;  // SafetyState
  int contacts = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();           // ground truth, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();           // ground truth, heading frame
  double yaw = 0.0, yaw_rate = 0.0;                             // ground truth
  double tilt = 0.0;                                            // base z vs world z, rad
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();           // estimated position
  Eigen::Vector3d estimate_velocity = Eigen::Vector3d::Zero();  // estimated, base frame
  Eigen::Vector3d command = Eigen::Vector3d::Zero();  // vx, vy, yaw rate after the limiter
  double max_torque = 0.0;                            // |τ| commanded, N m
  // The newest plan: cost, gap norm, iterations, planned base height at the horizon's end, and
  // the largest feedback gain.
  double plan_cost = 0.0, plan_gap = 0.0, plan_z_end = 0.0, plan_gain = 0.0;
  int plan_iterations = 0;
  std::array<Eigen::Vector3d, 4> feet{};  // ground truth foot frames, world (model kinematics)
};

struct Result {
  std::vector<Sample> samples;
  std::vector<double> solve_s;  // wall time of each plan()
  int solves = 0;
  int failed_solves = 0;
  int stalled_ticks = 0;                 // ticks inside blackouts (no sample is recorded for them)
  int low_ticks = 0;                     // blackout ticks with the trunk below 0.12 m
  std::vector<std::string> transitions;  // "t: FROM -> TO (reason): text"
};

// Runs the scenario. `progress`, when given, is called every options.progress_every ticks.
Result run(const Options& options, const std::function<void(const Sample&)>& progress = {});

}  // namespace quadmpc::lockstep
