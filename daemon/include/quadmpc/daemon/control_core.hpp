#pragma once
// The computation of one 1 kHz control tick, without any I/O: the control thread reads motor
// feedback and the IMU, calls tick(), encodes the joint commands it returns and sends them.
//
//   1. take the newest policy from the handoff (wait-free);
//   2. update the state estimate, with the contacts the policy plans for now (all four feet
//      when there is no policy, i.e. before the MPC drives);
//   3. evaluate the policy at now against the estimate, clamped to the torque limits;
//   4. step the safety machine with the motors' health, the estimate's tilt, the policy's age
//      and the solver's health;
//   5. turn the safety machine's actuator mode into per-joint commands (torque from the policy,
//      joint PD while standing up or sitting down, pure damping, or off);
//   6. push a telemetry record (dropped and counted if the ring is full), and hand the
//      estimate to the solver thread's mailbox.
// No allocation, no lock, no system call.
#include <array>
#include <cstdint>
#include <memory>

#include "quadmpc/daemon/estimate_mailbox.hpp"
#include "quadmpc/daemon/policy_evaluator.hpp"
#include "quadmpc/daemon/policy_handoff.hpp"
#include "quadmpc/daemon/safety_machine.hpp"
#include "quadmpc/daemon/state_estimator.hpp"
#include "quadmpc/daemon/telemetry_ring.hpp"

namespace quadmpc::daemon {

struct ControlCoreConfig {
  // How the MPC's policy reaches the joints: as torque with the Riccati feedback applied here
  // (τ = u_ff + K·δ, kp = kd = 0), or as joint impedance, where the drivers close a joint PD
  // around the policy's reference (q_des, dq_des, kp, kd) with the feed-forward u_ff.
  bool joint_impedance = false;
  double impedance_kp = 20.0;  // N m/rad
  double impedance_kd = 0.5;   // N m s/rad
  // Torque mode: each command also carries this PD around the joint state it was computed from
  // (q_des = q̂, dq_des = dq̂). When it arrives the PD adds almost nothing (the joint moved for
  // a fraction of a tick), so τ stays u_ff + K·δ; but when commands stop coming for a while (the
  // control computer stalls: this project's VM host blacks out vCPUs for 20–100 ms), the
  // drivers hold the joints where they were instead of playing the last torque open-loop.
  double hold_kp = 0.0;  // N m/rad
  double hold_kd = 0.0;  // N m s/rad
  PolicyEvaluatorConfig evaluator;
  SafetyConfig safety;
  StateEstimatorConfig estimator;
};

struct ControlInputs {
  std::int64_t now_ns = 0;
  std::int64_t lateness_ns = 0;  // wake-up minus deadline, for telemetry
  ImuSample imu;
  StateEstimator::JointVector q = StateEstimator::JointVector::Zero();   // joint positions
  StateEstimator::JointVector dq = StateEstimator::JointVector::Zero();  // joint velocities
  std::array<MotorHealth, kNumJoints> motors{};
  SafetyRequest request = SafetyRequest::None;
  bool estop = false;
  bool solver_failure = false;  // reported by the solver thread (NaN, divergence)
  // Since the newest IMU sample that said something new (0 before the first one): a frozen
  // IMU, sending the same reading over and over, counts as silent.
  std::int64_t imu_silent_ns = 0;
  bool imu_frozen = false;  // samples still arrive, all identical to the last new one
  // Log replay (quadmpcd --replay) has no commanded torque: the motors' measured torques then
  // confirm the scheduled contacts instead.
  bool use_measured_tau = false;
  StateEstimator::JointVector measured_tau = StateEstimator::JointVector::Zero();
};

// What each motor is told this tick, in the MIT-mode form the joint motors take:
// τ = kp·(q_des − q) + kd·(dq_des − dq) + τ_ff.
struct JointCommands {
  ActuatorMode mode = ActuatorMode::Disabled;
  std::array<double, kNumJoints> q_des{}, dq_des{}, kp{}, kd{}, tau_ff{};
};

class ControlCore {
 public:
  // The handoff and the ring are shared with other threads and must outlive the core.
  ControlCore(const dynamics::Model& model, const ControlCoreConfig& config,
              PolicyHandoff& policies, TelemetryRing& telemetry);

  const JointCommands& tick(const ControlInputs& in);
  // Publish every tick's estimate (and the safety state) to the solver thread from now on.
  void publishEstimatesTo(EstimateMailbox& mailbox) { estimates_ = &mailbox; }

  const StateEstimator& estimator() const { return estimator_; }
  StateEstimator& estimator() { return estimator_; }
  const PolicyCommand& lastEvaluation() const { return *last_evaluation_; }
  SafetyMachine& safety() { return safety_; }
  std::uint64_t ticks() const { return ticks_; }

 private:
  PolicyHandoff& policies_;
  TelemetryRing& telemetry_;
  EstimateMailbox* estimates_ = nullptr;
  StateEstimator estimator_;
  PolicyEvaluator evaluator_;
  SafetyMachine safety_;
  ControlCoreConfig config_;
  JointCommands commands_;
  const PolicyCommand* last_evaluation_ = nullptr;
  std::uint64_t ticks_ = 0;
  Eigen::VectorXd q_hat_, v_hat_;
  StateEstimator::JointVector applied_tau_ = StateEstimator::JointVector::Zero();
};

}  // namespace quadmpc::daemon
