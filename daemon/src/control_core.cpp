#include "quadmpc/daemon/control_core.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::daemon {

namespace {
// The contacts a policy plans at time t (its knot), all four feet without a usable policy.
ContactMask plannedContacts(const Policy* p, std::int64_t now_ns) {
  if (p == nullptr || !p->wellFormed()) return kAllFeet;
  const double tau = static_cast<double>(now_ns - p->t0_ns) / (p->dt * 1e9);
  if (!(tau >= 0.0)) return p->contacts[0];
  const int k = tau >= static_cast<double>(p->n) ? p->n - 1 : static_cast<int>(tau);
  return p->contacts[k];
}
}  // namespace

ControlCore::ControlCore(const dynamics::Model& model, const ControlCoreConfig& config,
                         PolicyHandoff& policies, TelemetryRing& telemetry)
    : policies_(policies),
      telemetry_(telemetry),
      estimator_(model, config.estimator),
      evaluator_(model, config.evaluator),
      safety_(config.safety),
      config_(config),
      q_hat_(kNq),
      v_hat_(kNv) {}

const JointCommands& ControlCore::tick(const ControlInputs& in) {
  ++ticks_;
  const Policy* policy = policies_.read();
  // While the MPC drives, the torques of the previous tick confirm the scheduled contacts (a
  // late touchdown must not count as stance); under joint PD the schedule is all four feet.
  const ContactMask planned = plannedContacts(policy, in.now_ns);
  if (commands_.mode == ActuatorMode::Mpc) {
    for (int j = 0; j < kNumJoints; ++j) {
      applied_tau_[j] = commands_.kp[j] * (commands_.q_des[j] - in.q[j]) +
                        commands_.kd[j] * (commands_.dq_des[j] - in.dq[j]) + commands_.tau_ff[j];
    }
    estimator_.update(in.imu, in.q, in.dq, planned, applied_tau_);
  } else if (in.use_measured_tau) {
    estimator_.update(in.imu, in.q, in.dq, planned, in.measured_tau);
  } else {
    estimator_.update(in.imu, in.q, in.dq, planned);
  }
  estimator_.configuration(q_hat_);
  estimator_.velocity(v_hat_);
  const PolicyCommand& eval = evaluator_.evaluate(policy, in.now_ns, q_hat_, v_hat_);
  last_evaluation_ = &eval;

  SafetyInputs s;
  s.now_ns = in.now_ns;
  s.request = in.request;
  s.estop = in.estop;
  s.motors = in.motors;
  for (int j = 0; j < kNumJoints; ++j) s.joint_position[j] = in.q[j];
  s.tilt_rad = estimator_.tilt();
  // No policy at all counts as stale: the MPC cannot drive without one.
  s.policy_stale = (eval.flags & (kEvalNoPolicy | kEvalStale)) != 0;
  s.imu_silent_ns = in.imu_silent_ns;
  s.imu_frozen = in.imu_frozen;
  s.policy_available = policy != nullptr;
  s.policy_saturated = (eval.flags & kEvalClamped) != 0;
  s.solver_failure = in.solver_failure || (eval.flags & (kEvalNonFinite | kEvalBadEstimate)) != 0;
  const SafetyOutput& out = safety_.step(s);

  JointCommands& c = commands_;
  c.mode = out.mode;
  c.q_des.fill(0.0);
  c.dq_des.fill(0.0);
  c.kp.fill(0.0);
  c.kd.fill(0.0);
  c.tau_ff.fill(0.0);
  switch (out.mode) {
    case ActuatorMode::Disabled:
      break;
    case ActuatorMode::JointPd:
      c.q_des = out.q_des;
      c.kp.fill(out.kp);
      c.kd.fill(out.kd);
      break;
    case ActuatorMode::Mpc:
      if (config_.joint_impedance) {
        const Policy::Control& limit = config_.evaluator.torque_limit;
        for (int j = 0; j < kNumJoints; ++j) {
          c.q_des[j] = eval.x_ref[7 + j];
          c.dq_des[j] = eval.x_ref[kNq + 6 + j];
          c.kp[j] = config_.impedance_kp;
          c.kd[j] = config_.impedance_kd;
          c.tau_ff[j] = std::clamp(eval.u_ff[j], -limit[j], limit[j]);
        }
      } else {
        for (int j = 0; j < kNumJoints; ++j) {
          c.tau_ff[j] = eval.u[j];
          c.q_des[j] = in.q[j];
          c.dq_des[j] = in.dq[j];
          c.kp[j] = config_.hold_kp;
          c.kd[j] = config_.hold_kd;
        }
      }
      break;
    case ActuatorMode::Damping:
      c.kd.fill(out.kd);
      break;
  }

  TelemetryRecord r;
  r.tick = ticks_;
  r.t_ns = in.now_ns;
  r.lateness_ns = in.lateness_ns;
  r.policy_seq = policy ? policy->seq : 0;
  r.evaluator_flags = eval.flags;
  r.safety_state = static_cast<std::uint8_t>(out.state);
  r.contacts = estimator_.contacts();
  for (int j = 0; j < kNumJoints; ++j) {
    r.q[j] = static_cast<float>(in.q[j]);
    r.dq[j] = static_cast<float>(in.dq[j]);
    r.tau_cmd[j] = static_cast<float>(c.tau_ff[j]);
  }
  for (int i = 0; i < 3; ++i) {
    r.base_position[i] = static_cast<float>(q_hat_[i]);
    r.base_velocity[i] = static_cast<float>(estimator_.baseVelocityWorld()[i]);
  }
  for (int i = 0; i < 4; ++i) r.base_orientation[i] = static_cast<float>(q_hat_[3 + i]);
  telemetry_.push(r);

  if (estimates_ != nullptr) {
    EstimateSnapshot& e = estimates_->writeSlot();
    e.t_ns = in.now_ns;
    e.tick = ticks_;
    e.q = q_hat_;
    e.v = v_hat_;
    e.contacts = estimator_.contacts();
    e.safety_state = static_cast<std::uint8_t>(out.state);
    estimates_->publish();
  }
  return c;
}

}  // namespace quadmpc::daemon
