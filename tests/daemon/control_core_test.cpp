// ControlCore: the pieces composed into one control tick. Stand-up under joint PD, the MPC's
// torques once standing, damping on a stale policy and on a silent motor, the telemetry, and
// no allocation in thousands of ticks.
#include "quadmpc/daemon/control_core.hpp"

#include <memory>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "quadmpc/dynamics/urdf.hpp"
#include "test_paths.hpp"

namespace quadmpc::daemon {
namespace {

namespace dyn = quadmpc::dynamics;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStart = 10'000 * kMs;

const dyn::Model& q12() {
  static const dyn::Model model =
      dyn::buildModelFromUrdf(test::source_path("config/robots/q12/robot.urdf"));
  return model;
}

std::array<double, kNumJoints> legPose(double hip, double thigh, double calf) {
  std::array<double, kNumJoints> pose;
  for (int leg = 0; leg < kNumFeet; ++leg) {
    pose[3 * leg] = hip;
    pose[3 * leg + 1] = thigh;
    pose[3 * leg + 2] = calf;
  }
  return pose;
}

ControlCoreConfig coreConfig() {
  ControlCoreConfig c;
  c.evaluator.torque_limit.setConstant(20.0);
  c.evaluator.max_policy_age_ns = 50 * kMs;
  for (int j = 0; j < kNumJoints; ++j) {
    c.safety.joint_lower[j] = q12().lower_position_limit[j];
    c.safety.joint_upper[j] = q12().upper_position_limit[j];
  }
  c.safety.standing_pose = legPose(0.0, 0.8, -1.5);
  c.safety.sitting_pose = legPose(0.0, 1.1, -2.6);
  c.safety.stand_up_duration_ns = 1000 * kMs;
  c.safety.motor_timeout_ns = 5 * kMs;
  return c;
}

ControlInputs sensors(std::int64_t t, const std::array<double, kNumJoints>& pose) {
  ControlInputs in;
  in.now_ns = t;
  in.imu.accel = Eigen::Vector3d(0.0, 0.0, 9.81);
  for (int j = 0; j < kNumJoints; ++j) in.q[j] = pose[j];
  for (auto& m : in.motors) m.last_reply_ns = t;
  return in;
}

void publishStandingPolicy(PolicyHandoff& handoff, std::int64_t t0, std::uint64_t seq,
                           double torque = 1.5) {
  Policy& p = handoff.writeSlot();
  p.t0_ns = t0;
  p.dt = 0.01;
  p.n = 50;
  p.seq = seq;
  const auto pose = legPose(0.0, 0.8, -1.5);
  for (auto& x : p.xs) {
    x.setZero();
    x[2] = 0.3;
    x[6] = 1.0;
    for (int j = 0; j < kNumJoints; ++j) x[7 + j] = pose[j];
  }
  for (int k = 0; k < p.n; ++k) {
    p.us[k].setConstant(torque);
    p.Ks[k].setZero();
    p.contacts[k] = kAllFeet;
  }
  handoff.publish();
}

struct Rig {
  explicit Rig(const ControlCoreConfig& config = coreConfig())
      : core(q12(), config, *handoff, *ring) {}
  std::unique_ptr<PolicyHandoff> handoff = std::make_unique<PolicyHandoff>();
  std::unique_ptr<TelemetryRing> ring = std::make_unique<TelemetryRing>();
  ControlCore core;
};

// Starts the stand-up from lying and publishes the standing policy for the moment it ends;
// returns that moment (the next tick there hands over to the MPC).
std::int64_t standUpWithPolicy(Rig& rig) {
  ControlInputs in = sensors(kStart, legPose(0.0, 1.1, -2.6));
  in.request = SafetyRequest::StandUp;
  rig.core.tick(in);
  const std::int64_t t = kStart + 1000 * kMs;
  publishStandingPolicy(*rig.handoff, t, 1);
  return t;
}

// Stands up; returns the time at which STAND was reached.
std::int64_t standUp(Rig& rig) {
  const std::int64_t t = standUpWithPolicy(rig);
  rig.core.tick(sensors(t, legPose(0.0, 0.8, -1.5)));
  return t;
}

TEST(DaemonControlCore, StandUpUsesJointPdThenThePolicyDrives) {
  Rig rig;
  const auto lying = legPose(0.0, 1.1, -2.6);
  ControlInputs in = sensors(kStart, lying);
  in.request = SafetyRequest::StandUp;
  const JointCommands& pd = rig.core.tick(in);
  EXPECT_EQ(pd.mode, ActuatorMode::JointPd);
  EXPECT_DOUBLE_EQ(pd.q_des[2], -2.6);  // the interpolation starts where the joints are
  EXPECT_DOUBLE_EQ(pd.kp[5], coreConfig().safety.pd_kp);
  EXPECT_DOUBLE_EQ(pd.tau_ff[0], 0.0);
  // Halfway through the stand-up, no policy yet: still PD (staleness is not watched here).
  const JointCommands& half = rig.core.tick(sensors(kStart + 500 * kMs, lying));
  EXPECT_EQ(half.mode, ActuatorMode::JointPd);
  EXPECT_NEAR(half.q_des[2], -2.6 + 0.5 * (-1.5 + 2.6), 1e-12);

  const std::int64_t t = kStart + 1000 * kMs;
  publishStandingPolicy(*rig.handoff, t, 1);
  const JointCommands& mpc = rig.core.tick(sensors(t, legPose(0.0, 0.8, -1.5)));
  EXPECT_EQ(rig.core.safety().state(), SafetyState::Stand);
  EXPECT_EQ(mpc.mode, ActuatorMode::Mpc);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(mpc.tau_ff[j], 1.5);
    EXPECT_DOUBLE_EQ(mpc.kp[j], 0.0);
  }
  EXPECT_EQ(rig.core.lastEvaluation().seq, 1u);

  TelemetryRecord r;
  int records = 0;
  while (rig.ring->pop(r)) ++records;
  EXPECT_EQ(records, 3);
  EXPECT_EQ(r.tick, 3u);
  EXPECT_EQ(r.policy_seq, 1u);
  EXPECT_EQ(r.safety_state, static_cast<std::uint8_t>(SafetyState::Stand));
  EXPECT_FLOAT_EQ(r.tau_cmd[7], 1.5f);
  EXPECT_FLOAT_EQ(r.base_orientation[3], 1.0f);
}

TEST(DaemonControlCore, JointImpedanceModeSendsThePolicysReferenceToTheDrivers) {
  ControlCoreConfig config = coreConfig();
  config.joint_impedance = true;
  config.impedance_kp = 20.0;
  config.impedance_kd = 0.5;
  Rig rig(config);
  const std::int64_t t = standUpWithPolicy(rig);
  // The joints sit 0.1 rad off the plan: in torque mode a gain would act here; in impedance
  // mode the drivers' PD does, around the policy's reference.
  const JointCommands& c = rig.core.tick(sensors(t, legPose(0.1, 0.9, -1.4)));
  ASSERT_EQ(c.mode, ActuatorMode::Mpc);
  const auto plan = legPose(0.0, 0.8, -1.5);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_NEAR(c.q_des[j], plan[j], 1e-12) << j;
    EXPECT_DOUBLE_EQ(c.dq_des[j], 0.0);
    EXPECT_DOUBLE_EQ(c.kp[j], 20.0);
    EXPECT_DOUBLE_EQ(c.kd[j], 0.5);
    EXPECT_DOUBLE_EQ(c.tau_ff[j], 1.5);  // the feed-forward alone
  }
}

// Torque mode with hold gains: the torque is still the policy's, and the drivers' PD sits on
// the joint state the command was computed from, so it only acts once the joints move away
// from it (commands stopped coming).
TEST(DaemonControlCore, TorqueModeHoldGainsCenterTheDriversPdOnTheMeasuredState) {
  ControlCoreConfig config = coreConfig();
  config.hold_kp = 20.0;
  config.hold_kd = 0.5;
  Rig rig(config);
  const std::int64_t t = standUpWithPolicy(rig);
  ControlInputs now = sensors(t, legPose(0.1, 0.9, -1.4));
  for (int j = 0; j < kNumJoints; ++j) now.dq[j] = 0.01 * j;
  const JointCommands& c = rig.core.tick(now);
  ASSERT_EQ(c.mode, ActuatorMode::Mpc);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(c.tau_ff[j], 1.5) << j;  // u_ff + K·δ with K = 0
    EXPECT_DOUBLE_EQ(c.q_des[j], now.q[j]) << j;
    EXPECT_DOUBLE_EQ(c.dq_des[j], now.dq[j]) << j;
    EXPECT_DOUBLE_EQ(c.kp[j], 20.0);
    EXPECT_DOUBLE_EQ(c.kd[j], 0.5);
    // What the driver applies at the state the command was computed from: the policy's torque.
    EXPECT_DOUBLE_EQ(
        c.kp[j] * (c.q_des[j] - now.q[j]) + c.kd[j] * (c.dq_des[j] - now.dq[j]) + c.tau_ff[j], 1.5);
  }
}

// A policy whose torque hits the limit is not handed the robot: STAND_UP holds the pose.
TEST(DaemonControlCore, StandUpDoesNotHandOverToASaturatingPolicy) {
  Rig rig;
  const std::int64_t t = standUpWithPolicy(rig);
  publishStandingPolicy(*rig.handoff, t, 2, 30.0);  // beyond the 20 N m torque limit
  const JointCommands& c = rig.core.tick(sensors(t, legPose(0.0, 0.8, -1.5)));
  EXPECT_EQ(rig.core.safety().state(), SafetyState::StandUp);
  EXPECT_EQ(c.mode, ActuatorMode::JointPd);
  // Once the policy agrees with the robot, the hold hands over.
  publishStandingPolicy(*rig.handoff, t + kMs, 3);
  EXPECT_EQ(rig.core.tick(sensors(t + kMs, legPose(0.0, 0.8, -1.5))).mode, ActuatorMode::Mpc);
}

TEST(DaemonControlCore, AStalePolicyDampsOnceItIsOlderThanTheLimit) {
  Rig rig;
  const std::int64_t t = standUp(rig);
  const auto pose = legPose(0.0, 0.8, -1.5);
  for (std::int64_t dt = 1; dt <= 50; ++dt) {
    rig.core.tick(sensors(t + dt * kMs, pose));
    ASSERT_EQ(rig.core.safety().state(), SafetyState::Stand) << dt;
  }
  const JointCommands& c = rig.core.tick(sensors(t + 51 * kMs, pose));
  EXPECT_EQ(rig.core.safety().state(), SafetyState::Damping);
  EXPECT_EQ(c.mode, ActuatorMode::Damping);
  EXPECT_DOUBLE_EQ(c.kd[0], coreConfig().safety.damping_kd);
  EXPECT_DOUBLE_EQ(c.tau_ff[0], 0.0);
  TransitionRecord last;
  while (rig.core.safety().transitions().pop(last)) {
  }
  EXPECT_EQ(last.reason, TransitionReason::StalePolicy);
}

TEST(DaemonControlCore, ASilentMotorDampsWithinTheTimeout) {
  Rig rig;
  const std::int64_t t = standUp(rig);
  const auto pose = legPose(0.0, 0.8, -1.5);
  int ticks_to_damping = 0;
  for (int k = 1; k <= 20; ++k) {
    ControlInputs in = sensors(t + k * kMs, pose);
    in.motors[3].last_reply_ns = t;  // motor 3 stops answering after t
    rig.core.tick(in);
    if (rig.core.safety().state() == SafetyState::Damping) {
      ticks_to_damping = k;
      break;
    }
  }
  EXPECT_EQ(ticks_to_damping, 6);  // the first tick with more than 5 ms of silence
  TransitionRecord last;
  while (rig.core.safety().transitions().pop(last)) {
  }
  EXPECT_EQ(last.reason, TransitionReason::MotorTimeout);
  EXPECT_EQ(last.motor, 3);
}

TEST(DaemonControlCore, TicksDoNotAllocate) {
  Rig rig;
  const auto pose = legPose(0.0, 0.8, -1.5);
  test::AllocationScope scope;
  const std::int64_t t = standUp(rig);
  for (int k = 1; k <= 5000; ++k) {
    if (k % 10 == 0) publishStandingPolicy(*rig.handoff, t + k * kMs, 1 + k / 10);
    ControlInputs in = sensors(t + k * kMs, pose);
    if (k == 2000) in.request = SafetyRequest::Locomote;
    rig.core.tick(in);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(rig.core.safety().state(), SafetyState::Locomote);
  EXPECT_EQ(rig.ring->dropped(), 5002u - kTelemetryCapacity);  // nobody drained
}

}  // namespace
}  // namespace quadmpc::daemon
