#include "quadmpc/daemon/safety_machine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace quadmpc::daemon {

const char* toString(SafetyState state) {
  switch (state) {
    case SafetyState::Off:
      return "OFF";
    case SafetyState::StandUp:
      return "STAND_UP";
    case SafetyState::Stand:
      return "STAND";
    case SafetyState::Locomote:
      return "LOCOMOTE";
    case SafetyState::SitDown:
      return "SIT_DOWN";
    case SafetyState::Damping:
      return "DAMPING";
  }
  return "?";
}

const char* toString(TransitionReason reason) {
  switch (reason) {
    case TransitionReason::OperatorRequest:
      return "operator request";
    case TransitionReason::StandUpComplete:
      return "stand-up complete";
    case TransitionReason::SitDownComplete:
      return "sit-down complete";
    case TransitionReason::Reset:
      return "reset";
    case TransitionReason::Refused:
      return "refused";
    case TransitionReason::EStop:
      return "e-stop";
    case TransitionReason::MotorError:
      return "motor error";
    case TransitionReason::MotorTimeout:
      return "motor timeout";
    case TransitionReason::OverTemperature:
      return "over-temperature";
    case TransitionReason::JointLimit:
      return "joint limit";
    case TransitionReason::Tilt:
      return "tilt";
    case TransitionReason::StalePolicy:
      return "stale policy";
    case TransitionReason::SolverFailure:
      return "solver failure";
    case TransitionReason::ImuTimeout:
      return "IMU timeout";
  }
  return "?";
}

SafetyMachine::SafetyMachine(const SafetyConfig& config) : config_(config) {
  auto fail = [](const char* what) {
    throw std::invalid_argument(std::string("SafetyConfig: ") + what);
  };
  if (config.motor_timeout_ns <= 0) fail("motor_timeout_ns must be positive");
  if (config.stand_up_duration_ns <= 0 || config.sit_down_duration_ns <= 0)
    fail("stand-up and sit-down durations must be positive");
  if (!(config.pd_kp > 0.0) || !(config.pd_kd >= 0.0)) fail("pd gains must be kp > 0, kd >= 0");
  if (!(config.damping_kd > 0.0)) fail("damping_kd must be positive (DAMPING needs kd > 0)");
  if (!(config.max_tilt_rad > 0.0) || !(config.joint_limit_margin >= 0.0))
    fail("max_tilt_rad must be positive and joint_limit_margin not negative");
  for (int j = 0; j < kNumJoints; ++j) {
    if (!(config.joint_lower[j] < config.joint_upper[j]))
      fail("every joint needs lower < upper limit");
    for (double pose : {config.standing_pose[j], config.sitting_pose[j]}) {
      if (pose < config.joint_lower[j] || pose > config.joint_upper[j])
        fail("standing and sitting poses must lie within the joint limits");
    }
  }
}

bool SafetyMachine::findFault(const SafetyInputs& in, bool mpc_active, Fault& fault, char* text,
                              std::size_t text_size) const {
  // Fixed priority: the most direct evidence of danger first.
  if (in.estop) {
    fault = {TransitionReason::EStop, -1};
    std::snprintf(text, text_size, "e-stop pressed");
    return true;
  }
  for (int m = 0; m < kNumJoints; ++m) {
    if (in.motors[m].error_code != 0) {
      fault = {TransitionReason::MotorError, m};
      std::snprintf(text, text_size, "motor %d error code %u", m,
                    static_cast<unsigned>(in.motors[m].error_code));
      return true;
    }
  }
  for (int m = 0; m < kNumJoints; ++m) {
    const std::int64_t silence = in.now_ns - in.motors[m].last_reply_ns;
    if (silence > config_.motor_timeout_ns) {
      fault = {TransitionReason::MotorTimeout, m};
      if (in.motors[m].last_reply_ns == 0) {
        // Typically a stand request in the first milliseconds after start: say so plainly.
        std::snprintf(text, text_size, "motor %d has not answered yet", m);
      } else {
        std::snprintf(text, text_size, "motor %d silent for %lld us", m,
                      static_cast<long long>(silence / 1000));
      }
      return true;
    }
  }
  for (int m = 0; m < kNumJoints; ++m) {
    if (!(in.motors[m].temperature_c <= config_.max_temperature_c)) {
      fault = {TransitionReason::OverTemperature, m};
      std::snprintf(text, text_size, "motor %d at %d C (limit %d C)", m,
                    static_cast<int>(in.motors[m].temperature_c),
                    static_cast<int>(config_.max_temperature_c));
      return true;
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const double q = in.joint_position[j];
    if (!(q >= config_.joint_lower[j] - config_.joint_limit_margin &&
          q <= config_.joint_upper[j] + config_.joint_limit_margin)) {
      fault = {TransitionReason::JointLimit, j};
      std::snprintf(text, text_size, "joint %d at %d mrad outside its limits", j,
                    std::isfinite(q) ? static_cast<int>(q * 1000.0) : 0);
      return true;
    }
  }
  if (!(std::abs(in.tilt_rad) <= config_.max_tilt_rad)) {
    fault = {TransitionReason::Tilt, -1};
    std::snprintf(text, text_size, "tilt %d mrad (limit %d mrad)",
                  std::isfinite(in.tilt_rad) ? static_cast<int>(in.tilt_rad * 1000.0) : 0,
                  static_cast<int>(config_.max_tilt_rad * 1000.0));
    return true;
  }
  // Outside STAND and LOCOMOTE the solver only prepares the handover: a failed solve there
  // holds the handover back (below) and the planner restarts cold, without damping a stand-up.
  if (mpc_active && in.solver_failure) {
    fault = {TransitionReason::SolverFailure, -1};
    std::snprintf(text, text_size, "solver NaN or divergence");
    return true;
  }
  if (mpc_active && in.imu_silent_ns > config_.imu_timeout_ns) {
    fault = {TransitionReason::ImuTimeout, -1};
    std::snprintf(
        text, text_size,
        in.imu_frozen ? "IMU frozen (identical samples) for %d ms" : "no IMU sample for %d ms",
        static_cast<int>(in.imu_silent_ns / 1'000'000));
    return true;
  }
  // A stale policy only matters while the policy drives the motors.
  if (mpc_active && in.policy_stale) {
    fault = {TransitionReason::StalePolicy, -1};
    std::snprintf(text, text_size, "policy older than its age limit");
    return true;
  }
  return false;
}

void SafetyMachine::record(SafetyState from, SafetyState to, TransitionReason reason, int motor,
                           const char* text, std::int64_t t_ns) {
  TransitionRecord r;
  r.t_ns = t_ns;
  r.from = from;
  r.to = to;
  r.reason = reason;
  r.motor = static_cast<std::int8_t>(motor);
  std::strncpy(r.text, text, sizeof(r.text) - 1);
  log_.push(r);  // a full log drops (and counts) rather than blocking the control thread
}

void SafetyMachine::enter(SafetyState to, TransitionReason reason, int motor, const char* text,
                          const SafetyInputs& in) {
  record(output_.state, to, reason, motor, text, in.now_ns);
  output_.state = to;
  entered_ns_ = in.now_ns;
  if (to == SafetyState::StandUp || to == SafetyState::SitDown) pose_start_ = in.joint_position;
}

void SafetyMachine::interpolatePose(const std::array<double, kNumJoints>& target,
                                    std::int64_t duration_ns, std::int64_t now_ns) {
  const double s = std::clamp(
      static_cast<double>(now_ns - entered_ns_) / static_cast<double>(duration_ns), 0.0, 1.0);
  // Smoothstep: zero velocity at both ends, so the PD target starts and stops gently.
  const double w = s * s * (3.0 - 2.0 * s);
  for (int j = 0; j < kNumJoints; ++j)
    output_.q_des[j] = pose_start_[j] + w * (target[j] - pose_start_[j]);
}

const SafetyOutput& SafetyMachine::step(const SafetyInputs& in) {
  const SafetyState state = output_.state;
  const bool active = state != SafetyState::Off && state != SafetyState::Damping;
  const bool mpc_active = state == SafetyState::Stand || state == SafetyState::Locomote;
  char text[sizeof(TransitionRecord::text)];
  Fault fault{};
  const bool faulty = findFault(in, mpc_active, fault, text, sizeof(text));

  if (active && faulty) {
    enter(SafetyState::Damping, fault.reason, fault.motor, text, in);
  } else {
    switch (state) {
      case SafetyState::Off:
        if (in.request == SafetyRequest::StandUp) {
          if (faulty) {
            record(state, state, TransitionReason::Refused, fault.motor, text, in.now_ns);
          } else {
            enter(SafetyState::StandUp, TransitionReason::OperatorRequest, -1, "stand up", in);
          }
        }
        break;
      case SafetyState::StandUp:
        if (in.request == SafetyRequest::SitDown) {
          enter(SafetyState::SitDown, TransitionReason::OperatorRequest, -1, "sit down", in);
        } else if (in.now_ns - entered_ns_ >= config_.stand_up_duration_ns && in.policy_available &&
                   !in.policy_saturated && !in.solver_failure) {
          enter(SafetyState::Stand, TransitionReason::StandUpComplete, -1, "standing", in);
        }
        break;
      case SafetyState::Stand:
        if (in.request == SafetyRequest::Locomote) {
          enter(SafetyState::Locomote, TransitionReason::OperatorRequest, -1, "locomote", in);
        } else if (in.request == SafetyRequest::SitDown) {
          enter(SafetyState::SitDown, TransitionReason::OperatorRequest, -1, "sit down", in);
        }
        break;
      case SafetyState::Locomote:
        if (in.request == SafetyRequest::Stand)
          enter(SafetyState::Stand, TransitionReason::OperatorRequest, -1, "stand", in);
        break;
      case SafetyState::SitDown:
        if (in.now_ns - entered_ns_ >= config_.sit_down_duration_ns)
          enter(SafetyState::Off, TransitionReason::SitDownComplete, -1, "sitting, motors off", in);
        break;
      case SafetyState::Damping:
        if (in.request == SafetyRequest::Reset) {
          if (faulty) {
            record(state, state, TransitionReason::Refused, fault.motor, text, in.now_ns);
          } else {
            enter(SafetyState::Off, TransitionReason::Reset, -1, "reset, motors off", in);
          }
        }
        break;
    }
  }

  // Actuation for the (possibly new) state.
  switch (output_.state) {
    case SafetyState::Off:
      output_.mode = ActuatorMode::Disabled;
      output_.kp = output_.kd = 0.0;
      break;
    case SafetyState::StandUp:
      output_.mode = ActuatorMode::JointPd;
      output_.kp = config_.pd_kp;
      output_.kd = config_.pd_kd;
      interpolatePose(config_.standing_pose, config_.stand_up_duration_ns, in.now_ns);
      break;
    case SafetyState::SitDown:
      output_.mode = ActuatorMode::JointPd;
      output_.kp = config_.pd_kp;
      output_.kd = config_.pd_kd;
      interpolatePose(config_.sitting_pose, config_.sit_down_duration_ns, in.now_ns);
      break;
    case SafetyState::Stand:
    case SafetyState::Locomote:
      output_.mode = ActuatorMode::Mpc;
      output_.kp = output_.kd = 0.0;
      break;
    case SafetyState::Damping:
      output_.mode = ActuatorMode::Damping;
      output_.kp = 0.0;
      output_.kd = config_.damping_kd;
      break;
  }
  return output_;
}

}  // namespace quadmpc::daemon
