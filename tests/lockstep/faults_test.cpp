// The IMU faults of the fault campaign (issue 18), on simulated time so that the detection
// latencies repeat exactly: q12 trots at 0.5 m/s with the shipped config (imu.timeout_s 0.05)
// and at t = 5 s its IMU drops out, freezes (repeats one reading exactly) or spikes. Each row of
// daemon/README.md's fault table ("Faults") is one test here; each prints its measured reaction.
#include "lockstep.hpp"
#include "lockstep_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "quadmpc/daemon/safety_machine.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

constexpr double kFaultAt = 5.0;

// q12 stands, trots at 0.5 m/s from 2.5 s, and meets `fault` at kFaultAt.
Options trotWith(Event fault) {
  static int instance = 0;
  Options o;
  o.config = test::source_path("config/q12.yaml");
  o.duration = 8.0;
  o.udp_port_base = 41000 + static_cast<int>(::getpid() % 400) * 20 + 4 * (instance++ % 10);
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  o.events.push_back(locomote(2.5, 0.5, 0.0));
  fault.t = kFaultAt;
  o.events.push_back(fault);
  return o;
}

Options trotWithImuFault(Event::Imu kind, double duration, double spike = 0.0) {
  Event fault;
  fault.kind = Event::Kind::ImuFault;
  fault.imu = kind;
  fault.duration = duration;
  fault.spike = spike;
  return trotWith(fault);
}

// When the robot first reached DAMPING after the fault, and the transition's text (-1: never).
double dampedAt(const Result& r, std::string* why) {
  for (const auto& s : r.samples) {
    if (s.t >= kFaultAt && s.state == static_cast<int>(SafetyState::Damping)) {
      for (const auto& t : r.transitions)
        if (t.find("DAMPING") != std::string::npos && why != nullptr) *why = t;
      return s.t;
    }
  }
  return -1.0;
}

Event faultEvent(Event::Kind kind, double duration) {
  Event e;
  e.kind = kind;
  e.duration = duration;
  return e;
}

// The trot after the fault: printed, and checked to stay in LOCOMOTE at the commanded speed.
void expectRodeThrough(const Result& r, const char* fault) {
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("%s: %s, forward %.3f m/s after it\n", fault,
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.vx);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(after.vx - 0.5), 0.1);
  EXPECT_GT(after.z_min, 0.2);
}

TEST(ImuFaults, ATwentyMillisecondDropoutIsRiddenThrough) {
  const Result r = run(trotWithImuFault(Event::Imu::Dropout, 0.020));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU dropout 20 ms: %s, forward %.3f m/s after it\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.vx);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.2);
}

TEST(ImuFaults, ATwoHundredMillisecondDropoutDampsAfterTheTimeout) {
  const Result r = run(trotWithImuFault(Event::Imu::Dropout, 0.200));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("IMU dropout 200 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  // The timeout is 50 ms; the last sample came at most a millisecond before the fault.
  EXPECT_GE(at - kFaultAt, 0.049);
  EXPECT_LE(at - kFaultAt, 0.053);
  EXPECT_NE(why.find("no IMU sample"), std::string::npos) << why;
}

TEST(ImuFaults, AFrozenImuIsTakenForASilentOneAndDamps) {
  const Result r = run(trotWithImuFault(Event::Imu::Freeze, 0.200));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("IMU frozen 200 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << "a frozen IMU went unnoticed\n" << transitions(r);
  EXPECT_LE(at - kFaultAt, 0.053);
  EXPECT_NE(why.find("IMU frozen"), std::string::npos) << why;
}

TEST(ImuFaults, ABriefFrozenStretchShorterThanTheTimeoutIsRiddenThrough) {
  const Result r = run(trotWithImuFault(Event::Imu::Freeze, 0.020));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU frozen 20 ms: %s\n", after.all_in_state ? "rode through" : "left LOCOMOTE");
  EXPECT_TRUE(after.all_in_state) << transitions(r);
}

TEST(ImuFaults, ASpikeOfTenMillisecondsIsRiddenThrough) {
  // +5 rad/s on every gyro axis and +50 m/s² on every accelerometer axis for 10 ms.
  const Result r = run(trotWithImuFault(Event::Imu::Spike, 0.010, 5.0));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU spike 10 ms: %s, height %.3f..%.3f m, tilt < %.3f rad after it\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.z_min, after.z_max,
              after.tilt);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.2);
}

}  // namespace
}  // namespace quadmpc::lockstep

// The CAN rows of the fault campaign: every bus loses each frame, each way, with probability p
// from t = 5 s (commands to the motors and their replies alike). A motor whose replies stop for
// safety.motor_timeout_s (5 ms shipped) damps the robot; a few lost replies in a row are ridden
// through on the last feedback.
namespace quadmpc::lockstep {
namespace {

Options trotWithCanLoss(double probability, double duration = 0.0) {
  Event loss = faultEvent(Event::Kind::CanLoss, duration);
  loss.loss = probability;
  return trotWith(loss);
}

TEST(CanFaults, OnePercentFrameLossIsRiddenThrough) {
  expectRodeThrough(run(trotWithCanLoss(0.01)), "CAN loss 1 %");
}

TEST(CanFaults, FivePercentFrameLossIsRiddenThrough) {
  const Result r = run(trotWithCanLoss(0.05));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("CAN loss 5 %%: %s, forward %.3f m/s\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.vx);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.2);
}

// At 20 % a motor's replies stop for the 5 ms timeout somewhere within a second (the chance of a
// lost command or reply is 36 % a tick, so five in a row on one of 12 motors is 7e-3 a tick):
// the daemon damps and says which motor.
TEST(CanFaults, TwentyPercentFrameLossDampsOnAMotorTimeout) {
  const Result r = run(trotWithCanLoss(0.20));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("CAN loss 20 %%: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3, why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  EXPECT_LE(at - kFaultAt, 1.0);
  EXPECT_NE(why.find("motor"), std::string::npos) << why;
}

// Every bus silent (all frames lost both ways) for a burst: shorter than the 5 ms motor timeout
// the robot rides through on the last feedback; longer, it damps at the timeout.
TEST(CanFaults, AThreeMillisecondSilenceOfEveryBusIsRiddenThrough) {
  const Result r = run(trotWithCanLoss(1.0, 0.003));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("CAN silence 3 ms: %s, forward %.3f m/s\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.vx);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
}

TEST(CanFaults, ATwentyMillisecondSilenceDampsAtTheMotorTimeout) {
  const Result r = run(trotWithCanLoss(1.0, 0.020));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("CAN silence 20 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  // The last reply came up to a tick before the silence began.
  EXPECT_GE(at - kFaultAt, 0.0049);
  EXPECT_LE(at - kFaultAt, 0.0071);
  EXPECT_NE(why.find("motor timeout"), std::string::npos) << why;
}

// A motor reboots while the robot trots: silent for 100 ms (its own CAN timeout disables it),
// then it answers again, disabled. The daemon damps at its 5 ms timeout and stays damped after
// the motor is back: a rebooted motor is never driven again without the operator.
TEST(CanFaults, AMotorRebootDampsAndTheDaemonStaysDampedAfterIt) {
  Event reboot;
  reboot.kind = Event::Kind::SilenceMotor;
  reboot.motor = 4;  // FR_thigh_joint
  reboot.duration = 0.1;
  const Result r = run(trotWith(reboot));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("motor reboot (100 ms silent): DAMPING after %.1f ms (%s), state at the end %d\n",
              (at - kFaultAt) * 1e3, why.c_str(), r.samples.back().state);
  ASSERT_GE(at, kFaultAt) << transitions(r);
  EXPECT_LE(at - kFaultAt, 0.0071);
  EXPECT_NE(why.find("motor 4 silent"), std::string::npos) << why;
  // Back for 2.9 s by the end of the run, and still damped.
  EXPECT_TRUE(window(r, kFaultAt + 0.2, 8.0, SafetyState::Damping).all_in_state) << transitions(r);
}

// Garbage on the buses from kFaultAt to the end (sim::FrameNoise): corrupted replies, second
// replies on a motor's IDs with random contents, frames of other devices. What the daemon takes
// as a joint position must stay the motor's (feedback_error: at most a tick's travel and the
// plausibility check's slack), and every torque it sends finite.
Options trotWithNoise(double corrupt, double impostor, double foreign) {
  Event noise = faultEvent(Event::Kind::CanNoise, 0.0);
  noise.noise = {corrupt, impostor, foreign};
  return trotWith(noise);
}

double worstFeedbackError(const Result& r) {
  double worst = 0.0;
  for (const auto& s : r.samples)
    if (s.t >= kFaultAt - 0.5 && s.state != static_cast<int>(SafetyState::Damping))
      worst = std::max(worst, s.feedback_error);
  return worst;
}

void expectFiniteTorques(const Result& r) {
  for (const auto& s : r.samples) ASSERT_TRUE(std::isfinite(s.max_torque)) << "t " << s.t;
}

void printNoise(const char* what, const Result& r) {
  std::printf(
      "%s: sent %llu corrupted, %llu impostors, %llu foreign; the daemon dropped %llu "
      "replies (%llu as implausible jumps), ignored %llu foreign frames; worst joint "
      "reading %.4f rad off\n",
      what, static_cast<unsigned long long>(r.noise_corrupted),
      static_cast<unsigned long long>(r.noise_impostors),
      static_cast<unsigned long long>(r.noise_foreign),
      static_cast<unsigned long long>(r.rejected_replies),
      static_cast<unsigned long long>(r.implausible_jumps),
      static_cast<unsigned long long>(r.foreign_frames), worstFeedbackError(r));
}

// 2 % of the replies corrupted: nearly all fail the ID nibble or the status check, and the rest
// the position's plausibility; a dropped reply is a lost one, which the trot rides through.
TEST(CanFaults, CorruptedRepliesAreDroppedAndRiddenThrough) {
  const Result r = run(trotWithNoise(0.02, 0.0, 0.0));
  printNoise("corrupted replies 2 %", r);
  expectRodeThrough(r, "corrupted replies 2 %");
  expectFiniteTorques(r);
  ASSERT_GT(r.noise_corrupted, 500u);
  // A corrupted reply that happens to decode to a position within the slack is kept (about 1 in
  // 20000 here): all but a few are dropped.
  EXPECT_GE(r.rejected_replies + 5, r.noise_corrupted);
  EXPECT_LT(worstFeedbackError(r), 0.2);
}

// 10 % of the replies followed by an impostor's on the same IDs, status and nibble intact: only
// the jump in position gives it away. Without the check, a reading would be off by radians.
TEST(CanFaults, ImpostorRepliesOnAMotorsIdsAreCaughtByTheirPositionJump) {
  const Result r = run(trotWithNoise(0.0, 0.10, 0.0));
  printNoise("impostor replies 10 %", r);
  expectRodeThrough(r, "impostor replies 10 %");
  expectFiniteTorques(r);
  ASSERT_GT(r.noise_impostors, 3000u);
  // Some impostors land within the slack of the true position (about 1 %): they pass, harmless.
  EXPECT_GE(r.implausible_jumps, r.noise_impostors * 95 / 100);
  EXPECT_LE(r.rejected_replies, r.noise_impostors);
  EXPECT_LT(worstFeedbackError(r), 0.2);
}

// A frame of another device after every reply (the traffic doubled): the bus's receive filter
// (the kernel's on SocketCAN, the endpoint's on udp://) lets only our motors' reply IDs
// through, so none reaches the motor code, let alone the controller.
TEST(CanFaults, FramesOnUnknownIdsAreFilteredOutByTheBus) {
  const Result r = run(trotWithNoise(0.0, 0.0, 1.0));
  printNoise("foreign frames after every reply", r);
  expectRodeThrough(r, "foreign frames after every reply");
  ASSERT_GT(r.noise_foreign, 30000u);
  EXPECT_EQ(r.foreign_frames, 0u);
  EXPECT_EQ(r.rejected_replies, 0u);
  EXPECT_LT(worstFeedbackError(r), 0.1);
}

// Every reply corrupted: every motor looks silent, and the motor timeout damps the robot, with
// no corrupted reading on the way.
TEST(CanFaults, EveryReplyCorruptedDampsOnTheMotorTimeout) {
  const Result r = run(trotWithNoise(1.0, 0.0, 0.0));
  printNoise("every reply corrupted", r);
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("every reply corrupted: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  EXPECT_LE(at - kFaultAt, 0.0071);
  EXPECT_NE(why.find("motor timeout"), std::string::npos) << why;
  expectFiniteTorques(r);
  EXPECT_LT(worstFeedbackError(r), 0.2);
}

}  // namespace
}  // namespace quadmpc::lockstep

namespace quadmpc::lockstep {
namespace {

// Host faults (issue 18): the solver starved (another process on its core, or hung) while the
// control loop goes on. The control loop follows the policy it has, along its trajectory with
// its gains, until the policy is older than safety.max_policy_age_s (50 ms shipped).
Options trotWithSolverStall(double duration) {
  return trotWith(faultEvent(Event::Kind::SolverStall, duration));
}

TEST(HostFaults, ASolverStarvedForTwentyMillisecondsIsRiddenThrough) {
  // The policy is then at most 20 ms + a solve period (10 ms) + its latency (4 ms) old.
  expectRodeThrough(run(trotWithSolverStall(0.020)), "solver starved 20 ms");
}

TEST(HostFaults, ASolverStarvedForTwoHundredMillisecondsDampsOnTheStalePolicy) {
  const Result r = run(trotWithSolverStall(0.200));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("solver starved 200 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  // The last policy was published up to a solve period plus its latency before the stall, so
  // it goes stale 50 ms after it was planned: 36–51 ms into the stall.
  EXPECT_GE(at - kFaultAt, 0.050 - 0.014 - 1e-9);
  EXPECT_LE(at - kFaultAt, 0.051 + 1e-9);
  EXPECT_NE(why.find("stale policy"), std::string::npos) << why;
  // Damping holds after the solver is back: the MPC does not take over again by itself.
  EXPECT_EQ(r.samples.back().state, static_cast<int>(SafetyState::Damping)) << transitions(r);
}

}  // namespace
}  // namespace quadmpc::lockstep
