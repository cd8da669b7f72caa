#pragma once
// The safety state machine of the control thread. Pure logic: it reads one snapshot of the
// robot's health per tick, decides the state and what the actuators should do, and records
// every transition with its reason in a fixed-size log that the I/O thread drains.
//
//   OFF ──request StandUp──▶ STAND_UP ──pose reached──▶ STAND ⇄ LOCOMOTE
//    ▲                                                    │ request SitDown
//    └──────────────── pose reached ── SIT_DOWN ◀─────────┘
//   any of STAND_UP, STAND, LOCOMOTE, SIT_DOWN ──fault──▶ DAMPING ──request Reset──▶ OFF
//
// OFF is already safe (motors disabled) and is left only when no fault is present; a StandUp
// request while a fault is present is refused and the refusal is logged like a transition
// (from = to = OFF) so the operator learns why. DAMPING (kp = 0, kd > 0) is entered from every
// active state; it is left only by an explicit Reset, once the e-stop is released and no fault
// remains, into OFF.
#include <array>
#include <cstdint>

#include "quadmpc/daemon/robot_dimensions.hpp"
#include "quadmpc/daemon/spsc_ring.hpp"

namespace quadmpc::daemon {

enum class SafetyState : std::uint8_t { Off, StandUp, Stand, Locomote, SitDown, Damping };

enum class TransitionReason : std::uint8_t {
  OperatorRequest,  // a requested transition
  StandUpComplete,  // the standing pose was reached
  SitDownComplete,  // the sitting pose was reached
  Reset,            // DAMPING left by the operator
  Refused,          // a request refused (the text says which fault blocks it)
  EStop,
  MotorError,    // a motor reported a non-zero error code
  MotorTimeout,  // no reply from a motor within the configured time
  OverTemperature,
  JointLimit,     // a joint beyond its limits (plus margin)
  Tilt,           // the estimated base tilt beyond its limit
  StalePolicy,    // the newest policy is older than the configured age
  SolverFailure,  // NaN or divergence in the solver or the evaluated command
  ImuTimeout,     // the IMU stopped while the MPC drives (the estimate would go blind)
};

const char* toString(SafetyState state);
const char* toString(TransitionReason reason);

struct TransitionRecord {
  std::int64_t t_ns = 0;
  SafetyState from = SafetyState::Off;
  SafetyState to = SafetyState::Off;
  TransitionReason reason = TransitionReason::OperatorRequest;
  std::int8_t motor = -1;  // the motor concerned (MotorError/Timeout/OverTemperature/JointLimit)
  char text[54] = {};      // short human-readable detail, NUL-terminated
};

// What the operator asks for (at most one per tick).
enum class SafetyRequest : std::uint8_t { None, StandUp, Locomote, Stand, SitDown, Reset };

struct MotorHealth {
  std::int64_t last_reply_ns = 0;  // CLOCK_MONOTONIC of the last feedback frame, 0: none yet
  std::uint8_t error_code = 0;     // the motor's error/state code, 0 = fine
  double temperature_c = 25.0;     // the hotter of the motor's and the driver's
};

// One tick's snapshot of everything the machine watches.
struct SafetyInputs {
  std::int64_t now_ns = 0;
  SafetyRequest request = SafetyRequest::None;
  bool estop = false;
  std::array<MotorHealth, kNumJoints> motors{};
  std::array<double, kNumJoints> joint_position{};  // measured, rad
  double tilt_rad = 0.0;      // angle between the base's z axis and the world's
  bool policy_stale = false;  // from the evaluator (only watched while the MPC drives)
  // The IMU has been silent for longer than its timeout (only watched while the MPC drives:
  // the joint PD of standing up and sitting down does not need it).
  std::int64_t imu_silent_ns = 0;
  bool imu_frozen = false;  // the silence is identical samples, not missing ones (for the reason)
  bool solver_failure = false;  // NaN / divergence from the solver or the evaluator
  // False until a policy has arrived. STAND_UP then holds the standing pose under joint PD
  // instead of handing over to an MPC that does not exist (it may still sit down).
  bool policy_available = true;
  // The policy's torque at this tick hits the torque limit on some joint. STAND_UP does not
  // hand over to such a policy (it keeps holding the pose and hands over once the policy agrees
  // with the robot): on this VM, a policy planned through a host stall during the stand-up
  // once swung both rear hips by a radian in 45 ms after the handover.
  bool policy_saturated = false;
};

struct SafetyConfig {
  std::int64_t motor_timeout_ns = 5'000'000;
  std::int64_t imu_timeout_ns = 50'000'000;
  double max_temperature_c = 80.0;
  std::array<double, kNumJoints> joint_lower{};  // rad
  std::array<double, kNumJoints> joint_upper{};
  double joint_limit_margin = 0.05;  // rad beyond the limits still tolerated
  double max_tilt_rad = 0.8;
  std::int64_t stand_up_duration_ns = 2'000'000'000;
  std::int64_t sit_down_duration_ns = 2'000'000'000;
  std::array<double, kNumJoints> standing_pose{};
  std::array<double, kNumJoints> sitting_pose{};
  double pd_kp = 40.0;  // stand-up / sit-down joint PD
  double pd_kd = 1.0;
  double damping_kd = 2.0;  // DAMPING: kp = 0, kd > 0
};

// How the actuators are driven this tick.
enum class ActuatorMode : std::uint8_t {
  Disabled,  // motors off (OFF)
  JointPd,   // q_des, kp, kd (STAND_UP, SIT_DOWN)
  Mpc,       // the policy's torques (STAND, LOCOMOTE)
  Damping,   // kp = 0, kd = damping_kd, no torque
};

struct SafetyOutput {
  SafetyState state = SafetyState::Off;
  ActuatorMode mode = ActuatorMode::Disabled;
  std::array<double, kNumJoints> q_des{};
  double kp = 0.0;
  double kd = 0.0;
};

using TransitionLog = SpscRing<TransitionRecord, 64>;

class SafetyMachine {
 public:
  // Throws std::invalid_argument on an inconsistent config (non-positive durations or gains,
  // lower limit above upper, a pose outside the limits).
  explicit SafetyMachine(const SafetyConfig& config);

  // One tick. Allocation-free and lock-free.
  const SafetyOutput& step(const SafetyInputs& in);

  SafetyState state() const { return output_.state; }
  const SafetyOutput& output() const { return output_; }
  // Filled by step() (producer: the control thread); drained by the I/O thread.
  TransitionLog& transitions() { return log_; }

 private:
  struct Fault {
    TransitionReason reason;
    int motor;
  };
  bool findFault(const SafetyInputs& in, bool mpc_active, Fault& fault, char* text,
                 std::size_t text_size) const;
  void enter(SafetyState to, TransitionReason reason, int motor, const char* text,
             const SafetyInputs& in);
  void record(SafetyState from, SafetyState to, TransitionReason reason, int motor,
              const char* text, std::int64_t t_ns);
  void interpolatePose(const std::array<double, kNumJoints>& target, std::int64_t duration_ns,
                       std::int64_t now_ns);

  SafetyConfig config_;
  SafetyOutput output_;
  std::int64_t entered_ns_ = 0;                  // when the current state was entered
  std::array<double, kNumJoints> pose_start_{};  // joint positions when STAND_UP/SIT_DOWN began
  TransitionLog log_;
};

}  // namespace quadmpc::daemon
