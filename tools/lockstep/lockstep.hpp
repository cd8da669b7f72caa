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
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "quadmpc/dds/commands.hpp"
#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::lockstep {

// A scripted change at time t (simulated seconds).
struct Event {
  // SolverStall: for `duration` the solver neither plans nor publishes (starved by another
  // process on its core, or hung), while the control loop goes on with the policy it has.
  enum class Kind { Command, Push, SilenceMotor, EStop, ImuFault, CanLoss, CanNoise, SolverStall };
  // ImuFault: for `duration`, the IMU sends nothing (Dropout), repeats its last reading exactly
  // (Freeze: a hung driver), or adds `spike` to its gyro, rad/s, and 10 × spike to its
  // accelerometer, m/s² (Spike).
  enum class Imu { Dropout, Freeze, Spike };
  double t = 0.0;
  Kind kind = Kind::Command;
  dds::Mode mode = dds::Mode::kStand;
  dds::Gait gait = dds::Gait::kTrot;
  dds::Velocity velocity;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // Push: world frame, N
  // Push: s. SilenceMotor: how long until the motor answers again (a reboot: its own CAN
  // timeout has disabled it meanwhile); 0 for the rest of the run.
  double duration = 0.0;
  int motor = 0;           // SilenceMotor: motor-table index
  Imu imu = Imu::Dropout;  // ImuFault
  double spike = 0.0;      // ImuFault Spike: rad/s
  // CanLoss: every bus loses each frame, each way, with this probability, for `duration` (0:
  // for the rest of the run).
  double loss = 0.0;
  // CanNoise: every bus's replies are corrupted, followed by an impostor or by another device's
  // frame with these probabilities (sim::FrameNoise), for `duration` (0: the rest of the run).
  sim::FrameNoise noise;
};

struct Options {
  std::string config = "config/q12.yaml";
  std::vector<std::string> settings;  // quadmpcd --set overrides
  double duration = 5.0;
  int solve_every = 10;   // control ticks between solves (10: 100 Hz)
  int solve_latency = 4;  // control ticks from estimate to published policy
  int udp_port_base = 47101;
  std::vector<Event> events;
  // The simulator's terrain (sim/mujoco/terrain.hpp); empty: the config's simulator.terrain.
  std::string terrain;
  // The simulator's ground friction coefficient; NaN: the config's simulator.friction.
  double friction = std::numeric_limits<double>::quiet_NaN();
  int progress_every = 500;  // ticks between progress() calls
  // Blackouts of the daemon's CPU, as this project's VM host causes them (20–130 ms about
  // twice a second, daemon/README.md): every stall_every_s, for stall_s, neither the control loop
  // nor the solver runs while the simulator goes on (its motors keep their last command).
  double stall_every_s = 0.0;  // 0: none
  double stall_s = 0.0;
  double stall_from_s = 0.0;  // the first blackout
  // Blackout ticks with the trunk below this fraction of the standing height count as low
  // (Result::low_ticks; 0.42 × 0.2848 m ≈ 0.12 m on q12).
  double low_height_ratio = 0.42;
  // Keep every n-th tick's Sample in Result::samples (an hour's soak would keep 3.6 million);
  // 0: none (a soak that measures its own memory looks at them through progress()).
  int keep_every = 1;
  // When set: the calling thread's allocations so far (tests/support alloc_counter.hpp). Each
  // control tick's and each solve's allocations from allocation_warmup_s on are then counted
  // (Result::tick_allocations, plan_allocations): the real-time paths must make none.
  std::function<std::uint64_t()> allocation_count;
  double allocation_warmup_s = 2.0;
};

// One row per control tick.
struct Sample {
  double t = 0.0;
  int state = 0;  // SafetyState
  int contacts = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // ground truth, world
  double ground_z = 0.0;  // the terrain's surface height under the base (truth), m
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
  double plan_violation = 0.0;  // the plan's largest constraint violation (PlanStats)
  // Ground truth foot frames, world (model kinematics).
  std::array<Eigen::Vector3d, 4> feet = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, 4> foot_force_z{};  // the simulator's ground force on each foot, z, N
  // The largest difference between a joint position the daemon took from its motor's reply
  // and the simulator's (rad, joint side; a reply lags by up to a tick).
  double feedback_error = 0.0;
};

struct Result {
  std::vector<Sample> samples;
  std::vector<double> solve_s;  // wall time of each plan()
  int solves = 0;
  int failed_solves = 0;
  int stalled_ticks = 0;  // ticks inside blackouts (no sample is recorded for them)
  // CAN frames the daemon sent that the simulator never took (a silent motor's, or datagrams the
  // loopback lost).
  std::uint64_t lost_frames = 0;
  // Every bus: what the simulator's FrameNoise sent (corrupted replies, impostor replies,
  // foreign frames), and what the daemon's MotorBus dropped (replies on its IDs, of which
  // implausible position jumps; frames on no motor's ID).
  std::uint64_t noise_corrupted = 0, noise_impostors = 0, noise_foreign = 0;
  std::uint64_t rejected_replies = 0, implausible_jumps = 0, foreign_frames = 0;
  // Options::allocation_count: allocations in control ticks and in solves after the warm-up,
  // and the solves that made any.
  std::uint64_t tick_allocations = 0, plan_allocations = 0;
  int allocating_solves = 0;
  // All of each iteration after the warm-up (the simulator, the buses, the bookkeeping of
  // Result and progress() too).
  std::uint64_t loop_allocations = 0;
  int low_ticks = 0;                          // blackout ticks with the trunk below 0.12 m
  std::vector<std::string> transitions;       // "t: FROM -> TO (reason): text"
  std::vector<std::string> transition_names;  // "FROM -> TO (reason)", the same transitions
  double duration = 0.0;                      // s, Options::duration
  double standing_height = 0.0;               // m, the config's standing pose
  double mass = 0.0;                          // kg, the model's total mass
  double gravity = 9.81;                      // m/s²
};

// What a run did, as quadmpc-lockstep --summary-json writes it.
struct Summary {
  double mean_vx = 0.0, mean_vy = 0.0, mean_wz = 0.0;  // second half, heading frame, truth
  double mean_est_vx = 0.0;  // second half, the estimator's forward velocity (base frame)
  double mean_z = 0.0;       // second half, truth
  // Truth, from the first tick in STAND (NaN: never); min_z above the terrain under the base.
  double min_z = 0.0, max_tilt = 0.0;
  double distance_x = 0.0;       // m, forward (world x) from the first sample to the last, truth
  double standing_height = 0.0;  // the config's
  std::vector<std::string> transitions;  // "FROM -> TO (reason)"
  int failed_solves = 0;
  double foot_slip_mm = 0.0;  // mean tangential travel of a foot per stance (NaN: no stance)
  int stances = 0;            // how many stances foot_slip_mm averages over
  // The plans' largest constraint violation from the first tick in STAND: median and max.
  double plan_violation_median = 0.0, plan_violation_max = 0.0;
};

// A foot is in contact while the simulator's vertical ground force on it exceeds this fraction
// of its share of the weight (m·g/4).
inline constexpr double kContactForceRatio = 0.05;
// Stances shorter than this are contact chatter, not steps, and are not counted.
inline constexpr double kMinStanceS = 0.02;

// The mean, over every stance of every foot, of the foot frame's horizontal path length from
// touchdown to lift-off. A stance is a maximal run of samples (at or after from_t) in which
// foot_force_z > contact_force_n, lasting at least kMinStanceS; the path is the sum of
// |Δ(x, y)| between its consecutive samples. Returns metres (NaN without any stance) and the
// number of stances in `stances`.
double meanFootSlip(const std::vector<Sample>& samples, double contact_force_n, double from_t,
                    int* stances = nullptr);

Summary summarize(const Result& result);
// The summary as a JSON object: mean_vx, mean_vy, mean_wz, mean_est_vx, mean_z, min_z, distance_x,
// max_tilt, standing_height, transitions, failed_solves, foot_slip_mm, stances,
// plan_violation_median, plan_violation_max (NaN written as null).
std::string toJson(const Summary& summary);

// The size of the config's robot, for scenarios scaled to it.
struct RobotSize {
  double mass = 0.0;                  // kg, the model's total mass
  double standing_height = 0.0;       // m, the config's standing pose
  double gravity = 9.81;              // m/s²
  std::array<double, 6> max_speed{};  // m/s, each gait's top speed (gaits.max_speed)
};
RobotSize robotSize(const Options& options);

// Runs the scenario. `progress`, when given, is called every options.progress_every ticks.
Result run(const Options& options, const std::function<void(const Sample&)>& progress = {});

}  // namespace quadmpc::lockstep
