#pragma once
// quadmpcd's view of config/<robot>.yaml: every section as a plain struct, and a validation
// that collects every problem it finds (not just the first) as "FILE: KEY: REASON" lines.
//
// Sections: buses: and motors: (transport/can's motor table), robot: (shared with the
// simulator), and the daemon's own: control:, imu:, safety:, commands:, gaits:, threads:,
// telemetry:, solver:, security:. config/examples/quadmpcd-commented.yaml documents every key.
#include <array>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/can/motor_table.hpp"
#include "quadmpc/daemon/control_core.hpp"
#include "quadmpc/dds/command_limits.hpp"
#include "quadmpc/dds/security.hpp"
#include "quadmpc/dynamics/model.hpp"

namespace quadmpc::daemon {

// A key that has no robot-independent default: loadDaemonConfig reports it missing.
inline constexpr double kRequired = std::numeric_limits<double>::quiet_NaN();
// A key whose default is derived from the robot's size (robot.standing_pose's height, the
// model's mass or leg length): loadDaemonConfig fills it in when the file leaves it out.
inline constexpr double kDerived = -1.0;

// Thrown by loadDaemonConfig(): what() holds every error, one per line.
class DaemonConfigError : public std::runtime_error {
 public:
  explicit DaemonConfigError(std::vector<std::string> errors);
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

enum class ControlMode {
  Torque,          // τ = u_ff + K·δ sent as torque, kp = kd = 0 (the Riccati feedback)
  JointImpedance,  // q_des, dq_des, kp, kd and τ_ff from the policy's reference
};

struct RobotConfig {
  std::string urdf_path;  // resolved against the config file's folder
  std::string imu_link = "imu_link";
  std::array<std::string, kNumFeet> feet{"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  std::map<std::string, double> standing_joints;  // rad
  double standing_height = 0.0;                   // m, base height of the standing pose
  double armature = 0.0;     // kg m², reflected rotor inertia per joint (added to the model)
  double foot_radius = 0.0;  // m, height of a foot frame above the ground it stands on
};

struct ControlConfig {
  ControlMode mode = ControlMode::Torque;
  double rate_hz = 1000.0;
  double impedance_kp = kRequired;  // JointImpedance only (required there), N m/rad at the joint
  double impedance_kd = kRequired;  // N m s/rad
  // Torque only: the drivers' own PD around the state each command was computed from
  // (ControlCoreConfig::hold_kp).
  double hold_kp = 0.0;  // N m/rad at the joint
  double hold_kd = 0.0;  // N m s/rad
  // N m at the joint, |τ| the evaluator allows; 0 (left out): each joint's URDF effort limit,
  // which then must exist.
  double torque_limit = 0.0;
};

struct ImuConfig {
  std::string source = "dds";  // the only source so far: sensor_msgs/Imu on `topic`
  std::string topic = "rt/imu";
  double timeout_s = 0.05;  // no sample for this long: logged as an IMU dropout
};

struct SafetyLimits {
  double motor_timeout_s = 0.005;
  double max_temperature_c = 80.0;
  double joint_limit_margin = 0.05;  // rad
  double max_tilt_rad = 0.8;
  double max_policy_age_s = 0.05;
  double stand_up_duration_s = 2.0;
  double sit_down_duration_s = 2.0;
  // Joint PD of the stand-up and sit-down, and DAMPING's kd: they depend on the robot's size
  // and its motors, so the config must give them.
  double pd_kp = kRequired;
  double pd_kd = kRequired;
  double damping_kd = kRequired;
  double shutdown_damping_s = 0.3;  // SIGINT/SIGTERM: damp this long, then disable
  // Joint limits (rad) overriding the URDF's, by joint name.
  std::map<std::string, std::array<double, 2>> joint_limits;
  std::map<std::string, double> sitting_joints;  // rad; joints not listed: URDF lower+margin
};

// kDerived entries are scaled to h = robot.standing_pose's base height when the file leaves
// them out (gaitDefaultsFor).
struct GaitDefaults {
  std::string gait = "trot";      // used when a locomote command names no gait
  double step_period = kDerived;  // s; 3·√(h/g)
  double duty_factor = 0.6;
  double step_height = kDerived;  // m; 0.28·h
  double body_height = kDerived;  // m; h
  // Footholds (daemon/include/quadmpc/daemon/foothold_planner.hpp): the capture-point gain k
  // (negative: √(h/g) of the body height) and the longest step from under the hip.
  double capture_gain = -1.0;
  double max_step = kDerived;  // m; 0.7·h
  // Velocity trim: the MPC tracks the command plus the integral of the estimated speed's
  // shortfall, gain in 1/s, bounded to ±velocity_trim_limit of the command's magnitude. Each
  // gait and robot otherwise leaves a steady offset of its own (q12 paced 0.19 m/s for 0.3).
  // 0 turns it off.
  double velocity_trim_gain = 1.0;
  double velocity_trim_limit = 0.5;
  // Per gait (gaits.<name>: {...}), indexed by GaitType (stand, trot, walk, pace, bound, pronk;
  // stand's unused):
  //   max_speed    top forward speed, m/s. kDerived: commands.max_forward_speed, the walk's 0.45
  //                of it (its cycle is two steps long: at the trot's top speed its stride does
  //                not fit under the hip; q12 walked at 0.45 m/s and fell at 0.6);
  //   period, duty_factor  the cycle, s, and the stance fraction of the walk and the pronk. The
  //                two-beat gaits (trot, pace, bound) follow step_period and duty_factor above,
  //                which the commands may change. kDerived: the walk 2 x step_period and 0.75,
  //                the pronk 0.8 x step_period and 0.6: its flight is then 0.32 x step_period
  //                (0.16 s on q12); with 0.5 and 0.5 it flew 0.25 s, the trunk bounced between
  //                0.13 and 0.36 m and q12 fell at 0.3 m/s.
  std::array<double, 6> max_speed{kDerived, kDerived, kDerived, kDerived, kDerived, kDerived};
  std::array<double, 6> period{kDerived, kDerived, kDerived, kDerived, kDerived, kDerived};
  //   step_height_scale  times the commanded (or configured) step height. Default 1, the
  //                bound's 0.73: at q12's blind-terrain lift of 0.385 h its top-speed bound fell
  //                (at 0.28 h it kept within 10 %).
  std::array<double, 6> step_height_scale{1.0, 1.0, 1.0, 1.0, 0.73, 1.0};
  std::array<double, 6> duty{kDerived, kDerived, kDerived, kDerived, kDerived, kDerived};
};

// The estimator's contact check and noises (StateEstimatorConfig). kDerived noises scale with
// the leg length L (RobotScale::leg_length, hip to foot in the standing pose).
struct EstimatorSettings {
  double contact_force_ratio = 0.5;       // of m·g/4: a scheduled foot below it counts as swinging
  double accel_noise = 0.5;               // m/s², the IMU's acceleration (a sensor property)
  double foot_stance_noise = kDerived;    // m/√s; 0.005·L
  double foot_swing_noise = kDerived;     // m/√s; 25·L
  double foot_position_noise = kDerived;  // m; 0.012·L
  double foot_velocity_noise = kDerived;  // m/s; 0.12·L per second
  double foot_height_noise = kDerived;    // m; 0.012·L
};

struct ThreadConfig {
  int priority = 0;    // SCHED_FIFO priority 1..99; 0: normal scheduling
  int cpu = -1;        // CPU to pin to; -1: any
  int stack_kb = 256;  // its stack (daemon/README.md "Threads and memory")
};

// Under mlockall every page of every thread's stack is resident, and glibc's default stack is
// 8 MB: with 12 threads that was 88 of quadmpcd's 142 MB. The deepest stack measured (the I/O
// thread, trotting) touched 32 kB.
struct ThreadsConfig {
  ThreadConfig control{80, -1, 256};
  ThreadConfig io{0, -1, 512};
  // Also the stack of its OpenMP team (solver.threads > 1), which runs the same code.
  ThreadConfig solver{60, -1, 1024};
  // Threads the libraries start: Cyclone DDS's (6), spdlog's (2).
  int library_stack_kb = 256;
  bool lock_memory = true;  // mlockall(MCL_CURRENT | MCL_FUTURE)
};

struct TelemetryConfig {
  double joint_states_rate_hz = 200.0;
  double status_rate_hz = 20.0;
  double odometry_rate_hz = 100.0;
  double tf_rate_hz = 50.0;  // rt/tf: odom → base and base → every link
  double plan_rate_hz = 10.0;  // the plan for viewers (rt/quadmpc/plan, …/path, …/markers); 0: off
  int dds_domain = -1;         // -1: ROS_DOMAIN_ID (default 0)
};

struct SolverWeights {
  double base_position = 100.0;
  double base_orientation = 100.0;
  double base_linear_velocity = 10.0;
  double base_angular_velocity = 10.0;
  double joint_position = 1.0;
  double joint_velocity = 0.1;
  double torque = 1e-3;
  double contact_force = 1e-4;
  double swing_foot = 1e3;
  double friction_cone = 10.0;
  double terminal_scale = 10.0;
};

// Which solver the MPC runs (solver.method).
enum class SolverMethod { kFddp, kBoxFddp, kProxDdp };
std::optional<SolverMethod> solverMethodFromString(const std::string& name);
const char* toString(SolverMethod method);

// Whether the backward pass runs on solver.threads (solver.parallel_riccati): auto times both
// ways during the first solves and keeps the faster.
enum class ParallelRiccatiSetting { kAuto, kOn, kOff };
std::optional<ParallelRiccatiSetting> parallelRiccatiFromString(const std::string& name);
const char* toString(ParallelRiccatiSetting setting);

// solver.constraints: the conditions the locomotion problem states as constraints. ProxDDP
// enforces them; FDDP and Box-FDDP see them as penalties (the friction cone and joint position
// limits always, with weights.friction_cone and a fixed 1e4; the others only when switched on).
struct SolverConstraintConfig {
  int cone_facets = 4;            // the inscribed pyramid's facets (ProxDDP's default config: 8)
  double min_normal_force = 0.0;  // N on every stance foot
  // The URDF's effort limits as a constraint term. Box-FDDP and ProxDDP (a Box-FDDP underneath)
  // project onto them anyway; as a penalty in the 1-iteration MPC they made bison's plans
  // diverge at the start of a trot.
  bool torque_limits = false;
  bool velocity_limits = false;  // the URDF's joint velocity limits
  bool swing_clearance = false;  // swinging feet above the ground the plan assumes
};

// solver.proxddp: the outer loop (solver_proxddp.hpp).
struct ProxDdpConfig {
  double mu_init = 1.0;  // a scale of each constraint's penalty (1: the penalty weights' own)
  double mu_min = 1e-6;
  double mu_update_factor = 0.1;
  double primal_tolerance = 1e-4;  // N, rad, rad/s, m: the largest violation the plan may keep
  double dual_tolerance = 1e-2;    // ‖Qu‖∞ of an inner solve good enough for an outer step
  bool update_multipliers_at_exit = true;  // the multipliers' update at the end of every solve
  double multiplier_limit = 1e3;           // their cap (KKT units)
  // β of ν_e ← (1 − β)·ν_e + β·ν̂. The full step (1) wound the multipliers up within seconds on
  // lynx at friction 0.25 (plans diverged); 0.2 kept every lockstep run standing.
  double multiplier_step = 0.2;
};

// The solver thread's MPC (mpc_planner.hpp).
struct SolverConfig {
  SolverMethod method = SolverMethod::kBoxFddp;
  int knots = 50;
  double dt = 0.01;
  int iterations = 1;
  int threads = 1;
  ParallelRiccatiSetting parallel_riccati = ParallelRiccatiSetting::kAuto;
  // Solves per second, on absolute deadlines. A solver that ran flat out at SCHED_FIFO would
  // starve everything else on its core and be throttled by the kernel's RT bandwidth limit
  // (sched_rt_runtime_us: stalls of ~50 ms once a second).
  double rate_hz = 100.0;
  // The most of its core the solver may take: after a solve of s seconds it rests at least
  // s·(1 − d)/d, even when that lowers the rate. The kernel's RT budget (95 % of each second)
  // is per CPU and shared with the control thread: a solver slower than its period would run
  // back to back, use up the budget, and the kernel would then stall the control thread too,
  // for tens of milliseconds (seen on this project's VM as 20–100 ms control gaps and falls).
  double max_duty_cycle = 0.8;
  double friction_coefficient = 0.7;
  SolverWeights weights;
  SolverConstraintConfig constraints;
  ProxDdpConfig proxddp;
};

struct DaemonConfig {
  std::string path;  // the file it came from
  can::MotorTable motors;
  RobotConfig robot;
  ControlConfig control;
  ImuConfig imu;
  SafetyLimits safety;
  dds::CommandLimits commands;
  GaitDefaults gaits;
  EstimatorSettings estimator;
  ThreadsConfig threads;
  TelemetryConfig telemetry;
  SolverConfig solver;
  // DDS Security: the `security:` section, else ROS 2's ROS_SECURITY_* variables (enclave
  // /robot unless ROS_SECURITY_ENCLAVE_OVERRIDE names another).
  dds::SecuritySettings security;
};

// Parses and validates. Throws DaemonConfigError with every problem found. `bus_overrides`
// are "NAME=SPEC" strings from the command line; `settings` are "section.key=VALUE" strings
// (`--set`) that replace or add one scalar of a map before parsing, e.g.
// "safety.motor_timeout_s=0.2". Both are applied before validation.
DaemonConfig loadDaemonConfig(const std::string& path,
                              const std::vector<std::string>& bus_overrides = {},
                              const std::vector<std::string>& settings = {});
// The same from the file's text (what the fuzz target feeds): `path` names the file in messages
// and is where relative paths (robot.urdf) are resolved from; it need not exist.
DaemonConfig parseDaemonConfig(std::string text, const std::string& path,
                               const std::vector<std::string>& bus_overrides = {},
                               const std::vector<std::string>& settings = {});

// What validation against the robot model needs beyond the config itself; built by
// loadDaemonConfig and kept by the daemon.
struct RobotBinding {
  // joint_to_motor[j]: index into motors.motors of model joint j (model v order).
  std::array<int, kNumJoints> joint_to_motor{};
};

// Checks the config against the model (joints, motors, limits against the motors' ranges) and
// appends "FILE: KEY: REASON" lines to errors. Returns the binding (valid only when no error).
RobotBinding bindToModel(const DaemonConfig& config, const dynamics::Model& model,
                         std::vector<std::string>& errors);

// The robot's model as the daemon uses it: the URDF plus the config's joint armature.
dynamics::Model buildRobotModel(const DaemonConfig& config);
// The standing state [q; v] of the config's standing pose, in the model's joint order.
Eigen::VectorXd standingState(const DaemonConfig& config, const dynamics::Model& model);

// The size-scaled defaults, for a robot whose standing base height is h (m) under gravity g:
// the commands: limits a file leaves out, and the gaits: defaults.
dds::CommandLimits commandLimitsFor(double h, double g = 9.81);
GaitDefaults gaitDefaultsFor(double h, double g = 9.81);
// The estimator's noises for a leg of length L (m); kDerived entries of `given` are replaced.
EstimatorSettings estimatorSettingsFor(const EstimatorSettings& given, double leg_length);

// The control core's configuration, in the model's joint order.
ControlCoreConfig makeControlCoreConfig(const DaemonConfig& config, const dynamics::Model& model);

}  // namespace quadmpc::daemon
