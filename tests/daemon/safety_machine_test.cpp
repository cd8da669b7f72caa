// SafetyMachine: the normal sequence, every fault from every state, refusals, reset, the PD
// interpolation, the transition log, allocation-freedom.
#include "quadmpc/daemon/safety_machine.hpp"

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace quadmpc::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

SafetyConfig testConfig() {
  SafetyConfig c;
  c.motor_timeout_ns = 5 * kMs;
  c.imu_timeout_ns = 50 * kMs;
  c.max_temperature_c = 80.0;
  c.joint_lower.fill(-1.0);
  c.joint_upper.fill(2.0);
  c.joint_limit_margin = 0.05;
  c.max_tilt_rad = 0.8;
  c.stand_up_duration_ns = 1000 * kMs;
  c.sit_down_duration_ns = 500 * kMs;
  c.standing_pose.fill(1.0);
  c.sitting_pose.fill(0.0);
  c.pd_kp = 40.0;
  c.pd_kd = 1.0;
  c.damping_kd = 2.0;
  return c;
}

// A healthy robot at time t: every motor answered just now, joints at `q`.
SafetyInputs healthy(std::int64_t t, double q = 0.0) {
  SafetyInputs in;
  in.now_ns = t;
  for (auto& m : in.motors) m.last_reply_ns = t;
  in.joint_position.fill(q);
  return in;
}

std::vector<TransitionRecord> drain(SafetyMachine& m) {
  std::vector<TransitionRecord> out;
  m.transitions().drain([&](const TransitionRecord& r) { out.push_back(r); });
  return out;
}

// A stand-up request at t = 0 with every joint at `pose`: the machine starts its joint PD.
void requestStandUpFrom(SafetyMachine& m, double pose) {
  SafetyInputs in = healthy(0, pose);
  in.request = SafetyRequest::StandUp;
  m.step(in);
}

// Drives a fresh machine into `target` through the normal sequence; returns the time reached.
std::int64_t driveTo(SafetyMachine& m, SafetyState target) {
  std::int64_t t = 0;
  if (target == SafetyState::Off) return t;
  requestStandUpFrom(m, 0.0);
  if (target == SafetyState::StandUp) return t;
  SafetyInputs in;
  t += 1000 * kMs;
  m.step(healthy(t, 1.0));
  if (target == SafetyState::Stand) return t;
  in = healthy(t += kMs, 1.0);
  in.request = target == SafetyState::SitDown ? SafetyRequest::SitDown : SafetyRequest::Locomote;
  m.step(in);
  if (target == SafetyState::Locomote || target == SafetyState::SitDown) return t;
  // Damping: an e-stop from LOCOMOTE.
  in = healthy(t += kMs, 1.0);
  in.estop = true;
  m.step(in);
  return t;
}

TEST(DaemonSafetyMachine, NormalSequenceWithReasons) {
  SafetyMachine m(testConfig());
  EXPECT_EQ(m.state(), SafetyState::Off);
  EXPECT_EQ(m.output().mode, ActuatorMode::Disabled);
  SafetyInputs in = healthy(0);
  in.request = SafetyRequest::StandUp;
  EXPECT_EQ(m.step(in).state, SafetyState::StandUp);
  EXPECT_EQ(m.output().mode, ActuatorMode::JointPd);
  EXPECT_EQ(m.step(healthy(999 * kMs, 0.9)).state, SafetyState::StandUp);
  EXPECT_EQ(m.step(healthy(1000 * kMs, 1.0)).state, SafetyState::Stand);
  EXPECT_EQ(m.output().mode, ActuatorMode::Mpc);
  in = healthy(1001 * kMs, 1.0);
  in.request = SafetyRequest::Locomote;
  EXPECT_EQ(m.step(in).state, SafetyState::Locomote);
  in = healthy(1002 * kMs, 1.0);
  in.request = SafetyRequest::SitDown;  // not from LOCOMOTE: ignored
  EXPECT_EQ(m.step(in).state, SafetyState::Locomote);
  in.request = SafetyRequest::Stand;
  EXPECT_EQ(m.step(in).state, SafetyState::Stand);
  in = healthy(1003 * kMs, 1.0);
  in.request = SafetyRequest::SitDown;
  EXPECT_EQ(m.step(in).state, SafetyState::SitDown);
  EXPECT_EQ(m.step(healthy(1502 * kMs, 0.1)).state, SafetyState::SitDown);
  EXPECT_EQ(m.step(healthy(1503 * kMs, 0.0)).state, SafetyState::Off);
  EXPECT_EQ(m.output().mode, ActuatorMode::Disabled);

  const auto log = drain(m);
  ASSERT_EQ(log.size(), 6u);
  const SafetyState expected_to[] = {SafetyState::StandUp,  SafetyState::Stand,
                                     SafetyState::Locomote, SafetyState::Stand,
                                     SafetyState::SitDown,  SafetyState::Off};
  const TransitionReason expected_reason[] = {
      TransitionReason::OperatorRequest, TransitionReason::StandUpComplete,
      TransitionReason::OperatorRequest, TransitionReason::OperatorRequest,
      TransitionReason::OperatorRequest, TransitionReason::SitDownComplete};
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].to, expected_to[i]) << i;
    EXPECT_EQ(log[i].reason, expected_reason[i]) << i;
    if (i > 0) {
      EXPECT_EQ(log[i].from, expected_to[i - 1]) << i;
    }
  }
  EXPECT_EQ(log[1].t_ns, 1000 * kMs);
  EXPECT_EQ(log[5].t_ns, 1503 * kMs);
}

TEST(DaemonSafetyMachine, StandUpInterpolatesTheJointTargetSmoothly) {
  SafetyMachine m(testConfig());
  SafetyInputs in = healthy(0, 0.2);  // starting pose 0.2, standing pose 1.0, over 1 s
  in.request = SafetyRequest::StandUp;
  EXPECT_DOUBLE_EQ(m.step(in).q_des[0], 0.2);
  EXPECT_DOUBLE_EQ(m.output().kp, 40.0);
  EXPECT_DOUBLE_EQ(m.output().kd, 1.0);
  // s = 0.5 → smoothstep 0.5 → 0.6; s = 0.25 → 0.15625 → 0.325.
  EXPECT_NEAR(m.step(healthy(500 * kMs, 0.5)).q_des[3], 0.6, 1e-12);
  EXPECT_NEAR(m.step(healthy(250 * kMs, 0.5)).q_des[11], 0.2 + 0.8 * 0.15625, 1e-12);
}

TEST(DaemonSafetyMachine, WithoutAPolicyStandUpHoldsThePoseUnderJointPd) {
  SafetyMachine m(testConfig());
  SafetyInputs in = healthy(0, 0.2);
  in.request = SafetyRequest::StandUp;
  in.policy_available = false;
  m.step(in);
  // Long after the interpolation ended: still STAND_UP, holding the standing pose (1.0).
  in = healthy(5000 * kMs, 1.0);
  in.policy_available = false;
  EXPECT_EQ(m.step(in).state, SafetyState::StandUp);
  EXPECT_EQ(m.output().mode, ActuatorMode::JointPd);
  EXPECT_DOUBLE_EQ(m.output().q_des[4], 1.0);
  EXPECT_DOUBLE_EQ(m.output().kp, 40.0);
  // It may sit down from there.
  in = healthy(5001 * kMs, 1.0);
  in.policy_available = false;
  in.request = SafetyRequest::SitDown;
  EXPECT_EQ(m.step(in).state, SafetyState::SitDown);
  // Once a policy exists, the same hold hands over to STAND.
  SafetyMachine m2(testConfig());
  in = healthy(0, 0.2);
  in.request = SafetyRequest::StandUp;
  in.policy_available = false;
  m2.step(in);
  in = healthy(5000 * kMs, 1.0);
  in.policy_available = false;
  m2.step(in);
  EXPECT_EQ(m2.step(healthy(5001 * kMs, 1.0)).state, SafetyState::Stand);
}

TEST(DaemonSafetyMachine, StandUpWaitsForAPolicyThatDoesNotSaturate) {
  SafetyMachine m(testConfig());
  requestStandUpFrom(m, 0.2);
  SafetyInputs in = healthy(5000 * kMs, 1.0);
  in.policy_saturated = true;
  EXPECT_EQ(m.step(in).state, SafetyState::StandUp);
  EXPECT_EQ(m.output().mode, ActuatorMode::JointPd);
  EXPECT_DOUBLE_EQ(m.output().q_des[4], 1.0);
  EXPECT_EQ(m.step(healthy(5001 * kMs, 1.0)).state, SafetyState::Stand);
  // Once the MPC drives, saturation is the torque clamp's business, not a fault.
  in = healthy(5002 * kMs, 1.0);
  in.policy_saturated = true;
  EXPECT_EQ(m.step(in).state, SafetyState::Stand);
}

// During the stand-up the solver only prepares the handover: a failed solve (a NaN seen once
// in 80 process runs, mid stand-up) holds the handover back instead of damping the joint PD;
// once the MPC drives, the same failure damps.
TEST(DaemonSafetyMachine, AFailedSolveHoldsTheHandoverBackAndDampsOnceTheMpcDrives) {
  SafetyMachine m(testConfig());
  requestStandUpFrom(m, 0.2);
  SafetyInputs in = healthy(5000 * kMs, 1.0);
  in.solver_failure = true;
  EXPECT_EQ(m.step(in).state, SafetyState::StandUp);
  EXPECT_EQ(m.output().mode, ActuatorMode::JointPd);
  EXPECT_EQ(drain(m).size(), 1u);  // only the stand-up itself was logged
  EXPECT_EQ(m.step(healthy(5001 * kMs, 1.0)).state, SafetyState::Stand);
  in = healthy(5002 * kMs, 1.0);
  in.solver_failure = true;
  EXPECT_EQ(m.step(in).state, SafetyState::Damping);
  const auto log = drain(m);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back().reason, TransitionReason::SolverFailure);
}

TEST(DaemonSafetyMachine, DampingHasZeroStiffnessAndPositiveDamping) {
  SafetyMachine m(testConfig());
  driveTo(m, SafetyState::Damping);
  ASSERT_EQ(m.state(), SafetyState::Damping);
  EXPECT_EQ(m.output().mode, ActuatorMode::Damping);
  EXPECT_EQ(m.output().kp, 0.0);
  EXPECT_EQ(m.output().kd, 2.0);
}

struct FaultCase {
  const char* name;
  TransitionReason reason;
  int motor;
  std::function<void(SafetyInputs&)> inject;
};

std::vector<FaultCase> allFaults() {
  return {
      {"estop", TransitionReason::EStop, -1, [](SafetyInputs& in) { in.estop = true; }},
      {"error", TransitionReason::MotorError, 4,
       [](SafetyInputs& in) { in.motors[4].error_code = 0x0A; }},
      {"timeout", TransitionReason::MotorTimeout, 7,
       [](SafetyInputs& in) { in.motors[7].last_reply_ns = in.now_ns - 5 * kMs - 1; }},
      {"hot", TransitionReason::OverTemperature, 2,
       [](SafetyInputs& in) { in.motors[2].temperature_c = 80.5; }},
      {"limit", TransitionReason::JointLimit, 9,
       [](SafetyInputs& in) { in.joint_position[9] = 2.06; }},
      {"limit_nan", TransitionReason::JointLimit, 0,
       [](SafetyInputs& in) { in.joint_position[0] = std::nan(""); }},
      {"tilt", TransitionReason::Tilt, -1, [](SafetyInputs& in) { in.tilt_rad = 0.81; }},
      {"solver", TransitionReason::SolverFailure, -1,
       [](SafetyInputs& in) { in.solver_failure = true; }},
      {"stale", TransitionReason::StalePolicy, -1,
       [](SafetyInputs& in) { in.policy_stale = true; }},
      {"imu", TransitionReason::ImuTimeout, -1,
       [](SafetyInputs& in) { in.imu_silent_ns = 50 * kMs + 1; }},
  };
}

const SafetyState kActiveStates[] = {SafetyState::StandUp, SafetyState::Stand,
                                     SafetyState::Locomote, SafetyState::SitDown};

TEST(DaemonSafetyMachine, EveryFaultDampsFromEveryActiveState) {
  for (const FaultCase& f : allFaults()) {
    for (SafetyState from : kActiveStates) {
      SCOPED_TRACE(std::string(f.name) + " from " + toString(from));
      SafetyMachine m(testConfig());
      const std::int64_t t = driveTo(m, from);
      ASSERT_EQ(m.state(), from);
      drain(m);
      SafetyInputs in = healthy(t + kMs, 0.5);
      f.inject(in);
      m.step(in);
      // A stale policy, a silent IMU and a failed solve only matter while the MPC drives
      // (STAND, LOCOMOTE).
      const bool mpc_only = f.reason == TransitionReason::StalePolicy ||
                            f.reason == TransitionReason::ImuTimeout ||
                            f.reason == TransitionReason::SolverFailure;
      const bool expect_damping =
          !mpc_only || from == SafetyState::Stand || from == SafetyState::Locomote;
      if (!expect_damping) {
        EXPECT_EQ(m.state(), from);
        EXPECT_TRUE(drain(m).empty());
        continue;
      }
      EXPECT_EQ(m.state(), SafetyState::Damping);
      EXPECT_EQ(m.output().mode, ActuatorMode::Damping);
      const auto log = drain(m);
      ASSERT_EQ(log.size(), 1u);
      EXPECT_EQ(log[0].from, from);
      EXPECT_EQ(log[0].to, SafetyState::Damping);
      EXPECT_EQ(log[0].reason, f.reason);
      EXPECT_EQ(log[0].motor, f.motor);
      EXPECT_EQ(log[0].t_ns, t + kMs);
      EXPECT_GT(std::strlen(log[0].text), 0u);
    }
  }
}

TEST(DaemonSafetyMachine, ThresholdsAreInclusiveOfTheLimit) {
  SafetyMachine m(testConfig());
  const std::int64_t t = driveTo(m, SafetyState::Locomote);
  SafetyInputs in = healthy(t + kMs, 0.5);
  in.motors[3].last_reply_ns = in.now_ns - 5 * kMs;  // exactly the timeout: still fine
  in.motors[5].temperature_c = 80.0;
  in.joint_position[1] = 2.05;
  in.joint_position[2] = -1.05;
  in.tilt_rad = -0.8;
  m.step(in);
  EXPECT_EQ(m.state(), SafetyState::Locomote);
}

TEST(DaemonSafetyMachine, FaultTextNamesTheCause) {
  SafetyMachine m(testConfig());
  const std::int64_t t = driveTo(m, SafetyState::Stand);
  drain(m);
  SafetyInputs in = healthy(t + 20 * kMs, 0.5);
  in.motors[7].last_reply_ns = t + 8 * kMs;  // silent 12 ms
  m.step(in);
  const auto log = drain(m);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_STREQ(log[0].text, "motor 7 silent for 12000 us");

  // A stand request before a motor has ever answered (just after start) says so.
  SafetyMachine fresh(testConfig());
  SafetyInputs early = healthy(20 * kMs);
  early.motors[0].last_reply_ns = 0;
  early.request = SafetyRequest::StandUp;
  fresh.step(early);
  const auto refused = drain(fresh);
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0].reason, TransitionReason::Refused);
  EXPECT_STREQ(refused[0].text, "motor 0 has not answered yet");
}

TEST(DaemonSafetyMachine, TheFirstFaultInPriorityOrderIsTheReason) {
  SafetyMachine m(testConfig());
  const std::int64_t t = driveTo(m, SafetyState::Locomote);
  drain(m);
  SafetyInputs in = healthy(t + kMs, 0.5);
  in.tilt_rad = 1.5;
  in.motors[1].temperature_c = 120.0;
  in.motors[6].error_code = 3;
  m.step(in);
  const auto log = drain(m);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_EQ(log[0].reason, TransitionReason::MotorError);
  EXPECT_EQ(log[0].motor, 6);
}

TEST(DaemonSafetyMachine, FaultsInOffRefuseStandUpAndAreLogged) {
  for (const FaultCase& f : allFaults()) {
    SCOPED_TRACE(f.name);
    SafetyMachine m(testConfig());
    SafetyInputs in = healthy(10 * kMs, 0.5);
    f.inject(in);
    m.step(in);  // a fault alone does not change OFF
    EXPECT_EQ(m.state(), SafetyState::Off);
    in.request = SafetyRequest::StandUp;
    m.step(in);
    const auto log = drain(m);
    if (f.reason == TransitionReason::StalePolicy || f.reason == TransitionReason::ImuTimeout ||
        f.reason == TransitionReason::SolverFailure) {
      // Not watched outside the MPC states: standing up (joint PD) is allowed.
      EXPECT_EQ(m.state(), SafetyState::StandUp);
      continue;
    }
    EXPECT_EQ(m.state(), SafetyState::Off);
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0].reason, TransitionReason::Refused);
    EXPECT_EQ(log[0].from, SafetyState::Off);
    EXPECT_EQ(log[0].to, SafetyState::Off);
  }
}

TEST(DaemonSafetyMachine, DampingIsLeftOnlyByResetOnceTheFaultIsGone) {
  SafetyMachine m(testConfig());
  std::int64_t t = driveTo(m, SafetyState::Damping);  // e-stop from LOCOMOTE
  drain(m);
  // Requests other than Reset do nothing; the fault clearing by itself does nothing.
  for (SafetyRequest r : {SafetyRequest::StandUp, SafetyRequest::Locomote, SafetyRequest::Stand,
                          SafetyRequest::SitDown, SafetyRequest::None}) {
    SafetyInputs in = healthy(t += kMs, 0.5);
    in.request = r;
    m.step(in);
    EXPECT_EQ(m.state(), SafetyState::Damping);
  }
  EXPECT_TRUE(drain(m).empty());
  SafetyInputs in = healthy(t += kMs, 0.5);
  in.estop = true;
  in.request = SafetyRequest::Reset;
  m.step(in);  // e-stop still held: refused
  EXPECT_EQ(m.state(), SafetyState::Damping);
  in.estop = false;
  m.step(in);
  EXPECT_EQ(m.state(), SafetyState::Off);
  const auto log = drain(m);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0].reason, TransitionReason::Refused);
  EXPECT_EQ(log[1].reason, TransitionReason::Reset);
  EXPECT_EQ(log[1].from, SafetyState::Damping);
  EXPECT_EQ(log[1].to, SafetyState::Off);
}

// Requests that do not apply to a state leave it unchanged and log nothing.
TEST(DaemonSafetyMachine, InapplicableRequestsAreIgnored) {
  const SafetyRequest all[] = {SafetyRequest::StandUp, SafetyRequest::Locomote,
                               SafetyRequest::Stand, SafetyRequest::SitDown, SafetyRequest::Reset};
  struct Allowed {
    SafetyState state;
    SafetyRequest request;
  };
  const Allowed allowed[] = {{SafetyState::Off, SafetyRequest::StandUp},
                             {SafetyState::StandUp, SafetyRequest::SitDown},
                             {SafetyState::Stand, SafetyRequest::Locomote},
                             {SafetyState::Stand, SafetyRequest::SitDown},
                             {SafetyState::Locomote, SafetyRequest::Stand}};
  for (SafetyState s : {SafetyState::Off, SafetyState::StandUp, SafetyState::Stand,
                        SafetyState::Locomote, SafetyState::SitDown}) {
    for (SafetyRequest r : all) {
      bool is_allowed = false;
      for (const Allowed& a : allowed) is_allowed |= a.state == s && a.request == r;
      if (is_allowed) continue;
      SCOPED_TRACE(std::string(toString(s)) + " request " + std::to_string(int(r)));
      SafetyMachine m(testConfig());
      const std::int64_t t = driveTo(m, s);
      drain(m);
      SafetyInputs in = healthy(t + kMs, 0.5);
      in.request = r;
      m.step(in);
      EXPECT_EQ(m.state(), s);
      EXPECT_TRUE(drain(m).empty());
    }
  }
}

TEST(DaemonSafetyMachine, AFullLogDropsAndCountsInsteadOfBlocking) {
  SafetyMachine m(testConfig());
  std::int64_t t = driveTo(m, SafetyState::Stand);  // 2 records
  for (int i = 0; i < 100; ++i) {
    SafetyInputs in = healthy(t += kMs, 1.0);
    in.request = i % 2 == 0 ? SafetyRequest::Locomote : SafetyRequest::Stand;
    m.step(in);
  }
  EXPECT_EQ(m.transitions().dropped(), 102u - TransitionLog::capacity());
  EXPECT_EQ(drain(m).size(), TransitionLog::capacity());
}

TEST(DaemonSafetyMachine, RejectsInconsistentConfigs) {
  auto broken = [](auto change) {
    SafetyConfig c = testConfig();
    change(c);
    return c;
  };
  EXPECT_THROW(SafetyMachine(broken([](SafetyConfig& c) { c.damping_kd = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(SafetyMachine(broken([](SafetyConfig& c) { c.motor_timeout_ns = 0; })),
               std::invalid_argument);
  EXPECT_THROW(SafetyMachine(broken([](SafetyConfig& c) { c.joint_lower[3] = 3.0; })),
               std::invalid_argument);
  EXPECT_THROW(SafetyMachine(broken([](SafetyConfig& c) { c.standing_pose[5] = 2.5; })),
               std::invalid_argument);
  EXPECT_THROW(SafetyMachine(broken([](SafetyConfig& c) { c.stand_up_duration_ns = -1; })),
               std::invalid_argument);
}

TEST(DaemonSafetyMachine, StepDoesNotAllocate) {
  SafetyMachine m(testConfig());
  test::AllocationScope scope;
  std::int64_t t = 0;
  for (int cycle = 0; cycle < 20; ++cycle) {
    SafetyInputs in = healthy(t += kMs, 0.5);
    in.request = SafetyRequest::StandUp;
    m.step(in);
    m.step(healthy(t += 1000 * kMs, 1.0));
    in = healthy(t += kMs, 1.0);
    in.motors[cycle % kNumJoints].last_reply_ns = 0;  // timeout with formatted text
    m.step(in);
    in = healthy(t += kMs, 1.0);
    in.request = SafetyRequest::Reset;
    m.step(in);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(m.state(), SafetyState::Off);
}

}  // namespace
}  // namespace quadmpc::daemon
