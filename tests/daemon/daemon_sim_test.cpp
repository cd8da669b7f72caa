// quadmpcd and quadmpc-sim as separate processes: CAN over udp:// buses (ports unique to this
// test process), IMU, commands and status over real Cyclone DDS (a domain of 231..250 locked per
// test process, beside the ranges tests/dds and tests/sim use). Commands come from quadmpc-ctl, the
// operator's tool.
//
// Timing is never asserted tightly: this runs on a loaded 2-core VM where the simulator itself
// falls behind by tens of milliseconds and the whole VM stalls for up to a few hundred now and
// then, so the daemon runs with a 0.2 s motor timeout and 1 s policy and IMU age limits (--set),
// the simulated motors with a 0.3 s CAN timeout (config()), and every wait has a generous
// deadline. The 5 ms motor-timeout reaction is checked on simulated
// time by tests/lockstep. The tests run one at a time (RUN_SERIAL): two closed loops at once
// would share two cores.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;
namespace dds = quadmpc::dds;
using quadmpc::test::TruthSample;

// q12 (config/q12.yaml) with 1 s policy and IMU age limits.
class DaemonWithSim : public quadmpc::test::DaemonSimSession {
 protected:
  // Standing height of the shipped standing pose (config/q12.yaml robot.standing_pose).
  static constexpr double kStandingHeight = 0.2848;
  // The commanded body height (config/q12.yaml gaits.body_height).
  static constexpr double kBodyHeight = 0.285;

  // Stands the robot up under the MPC, has quadmpc-ctl walk with `walk_args`, lets 4 s
  // accelerate and settle and records the next 16 s. `settle_z_min` is the lowest trunk of the
  // first 4 s. Fails the test (fatally) when the daemon leaves LOCOMOTE.
  Means locomoteFor16Seconds(const std::vector<std::string>& walk_args, double& settle_z_min) {
    auto sim = startSim();
    auto daemon = startDaemon();
    standUnderMpc(*sim, *daemon);
    auto walker = walk(walk_args);
    Means m;
    [&] {
      ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
      const auto settle = record(4s, kModeLocomote);
      ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
      const auto s = record(16s, kModeLocomote);
      ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
      ASSERT_GT(s.size(), 1000u);
      settle_z_min = means(settle).z_min;
      m = means(s);
    }();
    walker->signal(SIGINT);
    walker->wait(10s);
    return m;
  }
};

#ifndef QUADMPC_SIM_GAIT_TESTS
TEST_F(DaemonWithSim, StandsUpThenTheMpcHoldsTheHeightFor10Seconds) {
  auto sim = startSim();
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return have_status_ && have_truth_; }, 30s)) << logs(*sim, *daemon);
  EXPECT_EQ(mode_, kModePassive);
  // Powered up with the motors disabled: the trunk rests low.
  ASSERT_TRUE(waitFor([&] { return height_ < 0.15; }, 20s)) << height_ << logs(*sim, *daemon);
  ASSERT_EQ(ctl({"stand"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModeStandUp; }, 10s)) << logs(*sim, *daemon);
  // Joint PD to the standing pose (2 s), then the MPC takes over (STAND) and holds it.
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 30s)) << logs(*sim, *daemon);
  waitFor([] { return false; }, 1s);
  const auto s = record(10s, kModeStand);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  ASSERT_GT(s.size(), 1000u);  // 500 Hz ground truth; a loaded machine may drop some
  const Means m = means(s);
  std::printf("MPC stand, 10 s: base height %.4f..%.4f m (target %.3f), solver %.0f Hz\n", m.z_min,
              m.z_max, kBodyHeight, solver_rate_);
  EXPECT_LT(std::abs(m.z_min - kBodyHeight), 0.01);
  EXPECT_LT(std::abs(m.z_max - kBodyHeight), 0.01);
  EXPECT_GT(solver_rate_, 50.0);  // 100 Hz configured
  EXPECT_EQ(fault_mask_, 0u) << reasons_;

  // SIGTERM: damp, disable, exit 0. Disabled motors let the trunk sink back down.
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
  const auto out = daemon->output();
  EXPECT_NE(out.find("damping, then disabling the motors"), std::string::npos) << out;
  EXPECT_NE(out.find("motors disabled"), std::string::npos) << out;
  EXPECT_TRUE(waitFor([&] { return height_ < 0.15; }, 20s)) << height_ << logs(*sim, *daemon);
}

TEST_F(DaemonWithSim, ASilentMotorDampsWithTheReasonPublished) {
  auto sim = startSim(
      "name: silent\nevents:\n"
      "  - at: 3.0\n    gait_command: {mode: stand}\n"
      "  - at: 8.0\n    motor_silent: {joint: FR_thigh_joint}\n");
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 40s)) << logs(*sim, *daemon);
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeFault; }, 40s)) << logs(*sim, *daemon);
  EXPECT_NE(reasons_.find("motor"), std::string::npos) << reasons_;
  const auto out = daemon->output();
  EXPECT_NE(out.find("STAND -> DAMPING (motor timeout): motor 4 silent"), std::string::npos) << out;
  // No crash: still publishing, and a clean stop.
  have_status_ = false;
  EXPECT_TRUE(waitFor([&] { return have_status_; }, 10s));
  daemon->signal(SIGINT);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

TEST_F(DaemonWithSim, EStopFromQuadmpcCtlDampsAtOnce) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  // rt/joint_states comes at 200 Hz by the config; count over 3 s, expecting at least half
  // of 100 Hz (a loaded machine may delay the I/O thread, never the count by this much).
  dds::Topic<dds::msg::JointState> joints_topic(*participant_, dds::topics::kJointStates);
  dds::Reader<dds::msg::JointState> joints_reader(*participant_, joints_topic,
                                                  dds::Qos::telemetry(400));
  dds::Sample<dds::msg::JointState> joints;
  std::size_t joint_messages = 0, names = 0;
  waitFor(
      [&] {
        while (joints_reader.take(joints).value()) {
          ++joint_messages;
          names = dds::view(joints->name).size();
        }
        return false;
      },
      3s);
  EXPECT_GE(joint_messages, 150u) << "in 3 s";
  std::printf("rt/joint_states: %zu messages in 3 s\n", joint_messages);
  EXPECT_EQ(names, 12u);
  EXPECT_GT(bus_rx_, 1000u);  // the motors' feedback, counted per bus in the status
  ASSERT_EQ(ctl({"estop", "--reason", "test"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModeFault; }, 10s)) << logs(*sim, *daemon);
  EXPECT_NE(reasons_.find("estop"), std::string::npos) << reasons_;
  EXPECT_NE(daemon->output().find("STAND -> DAMPING (e-stop)"), std::string::npos)
      << daemon->output();
  // A stand command does not leave DAMPING; clearing the e-stop does (to OFF).
  ASSERT_EQ(ctl({"stand"}), 0);
  waitFor([] { return false; }, 1s);
  EXPECT_EQ(mode_, kModeFault);
  ASSERT_EQ(ctl({"clear-estop"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModePassive; }, 10s)) << logs(*sim, *daemon);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

#endif  // !QUADMPC_SIM_GAIT_TESTS

#ifdef QUADMPC_SIM_GAIT_TESTS
// Trot, turn and push as real-time processes (the extra label sim-gait). This VM's host stops
// its vCPUs for 20-130 ms about twice a second, the daemon and the simulator together; the
// simulated world pauses with them (quadmpc-sim --max-catch-up). tests/lockstep checks the
// controller blacked out while the world moves on, on simulated time.
TEST_F(DaemonWithSim, TrotsAtHalfAMetrePerSecondFor20Seconds) {
  // 20 s of trot: the first 4 s accelerate (1 m/s² limit) and settle, the next 16 s count.
  double settle_z_min = 0.0;
  const Means m = locomoteFor16Seconds({"--vx", "0.5", "--duration", "40"}, settle_z_min);
  if (HasFatalFailure()) return;
  std::printf(
      "trot at 0.5 m/s: mean forward %.3f m/s, lateral %.3f m/s, yaw rate %.3f rad/s, "
      "height %.3f..%.3f m, tilt < %.3f rad, solver %.0f Hz\n",
      m.v_forward, m.v_lateral, m.yaw_rate, m.z_min, m.z_max, m.tilt_max, solver_rate_);
  EXPECT_LT(std::abs(m.v_forward - 0.5), 0.05);
  EXPECT_GT(std::min(settle_z_min, m.z_min), 0.2);  // no fall
  EXPECT_LT(m.tilt_max, 0.3);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
}

// The walk and the pace as real-time processes: the walk re-spaces the horizon over its 1 s
// cycle (50 × 20 ms) and the pace sways on lateral pairs; each keeps within 10 % of 0.3 m/s.
class DaemonWithSimGait : public DaemonWithSim,
                          public ::testing::WithParamInterface<const char*> {};

TEST_P(DaemonWithSimGait, KeepsThreeTenthsOfAMetrePerSecondFor16Seconds) {
  double settle_z_min = 0.0;
  const Means m =
      locomoteFor16Seconds({"--vx", "0.3", "--gait", GetParam(), "--duration", "40"}, settle_z_min);
  if (HasFatalFailure()) return;
  std::printf(
      "%s at 0.3 m/s: mean forward %.3f m/s, lateral %.3f, height %.3f..%.3f m, tilt < "
      "%.3f rad, solver %.0f Hz\n",
      GetParam(), m.v_forward, m.v_lateral, m.z_min, m.z_max, m.tilt_max, solver_rate_);
  EXPECT_LT(std::abs(m.v_forward - 0.3), 0.03);
  // No fall: above half the standing height, as the lockstep gait tests judge it (the pace's
  // first strides dip the trunk to 0.18 m before it settles at 0.26-0.30).
  EXPECT_GT(std::min(settle_z_min, m.z_min), 0.5 * kStandingHeight);
  EXPECT_LT(m.tilt_max, 0.3);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
}

INSTANTIATE_TEST_SUITE_P(WalkAndPace, DaemonWithSimGait, ::testing::Values("walk", "pace"));

TEST_F(DaemonWithSim, TurnsInPlaceAtHalfARadianPerSecond) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  auto walker = walk({"--yaw", "0.5", "--duration", "40"});
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
  record(3s, kModeLocomote);
  const auto s = record(10s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  const Means m = means(s);
  std::printf(
      "turn at 0.5 rad/s: mean yaw rate %.3f rad/s, forward %.3f, lateral %.3f m/s, "
      "height > %.3f m\n",
      m.yaw_rate, m.v_forward, m.v_lateral, m.z_min);
  EXPECT_LT(std::abs(m.yaw_rate - 0.5), 0.05);
  EXPECT_LT(std::abs(m.v_forward), 0.1);  // in place
  EXPECT_LT(std::abs(m.v_lateral), 0.1);
  EXPECT_GT(m.z_min, 0.2);
  walker->signal(SIGINT);
  walker->wait(10s);
}

TEST_F(DaemonWithSim, RecoversFromALateralPushWhileTrotting) {
  // The scenario drives the session on simulated time: stand up at 1 s, trot at 0.5 m/s from
  // 5 s, a 40 N push to the left for 0.1 s at 12 s.
  auto sim = startSim(
      "name: push\nevents:\n"
      "  - at: 1.0\n    gait_command: {mode: stand}\n"
      "  - at: 5.0\n    gait_command: {mode: locomote, gait: trot, vx: 0.5, repeat_hz: 10, "
      "until: 40}\n"
      "  - at: 12.0\n    push: {force: [0, 40, 0], duration: 0.1}\n");
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 60s)) << logs(*sim, *daemon);
  ASSERT_TRUE(waitFor([&] { return sim_time_ > 10.0; }, 60s)) << logs(*sim, *daemon);
  const auto all = record(10s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  // Split on simulated time: before the push, the push and its recovery, after.
  std::vector<TruthSample> before, during, after;
  for (const auto& x : all) {
    if (x.t < 11.5)
      before.push_back(x);
    else if (x.t < 12.0)
      continue;
    else if (x.t < 15.0)
      during.push_back(x);
    else if (x.t < 19.0)
      after.push_back(x);
  }
  ASSERT_FALSE(before.empty() || during.empty() || after.empty())
      << before.size() << " " << during.size() << " " << after.size() << " samples, from "
      << (all.empty() ? 0.0 : all.front().t) << " to " << sim_time_ << " s";
  const Means b = means(before), d = means(during), a = means(after);
  double peak_lateral = 0.0;
  for (const auto& x : during) peak_lateral = std::max(peak_lateral, std::abs(x.v_lateral));
  std::printf(
      "push 40 N x 0.1 s: peak lateral speed %.3f m/s; forward %.3f before, %.3f after; "
      "height > %.3f m, tilt < %.3f rad\n",
      peak_lateral, b.v_forward, a.v_forward, std::min(d.z_min, a.z_min),
      std::max(d.tilt_max, a.tilt_max));
  EXPECT_GT(peak_lateral, 0.1);  // the push was felt
  EXPECT_GT(std::min(d.z_min, a.z_min), 0.2);
  EXPECT_LT(std::max(d.tilt_max, a.tilt_max), 0.4);
  EXPECT_LT(std::abs(a.v_forward - 0.5), 0.1);  // back on its command
  EXPECT_LT(std::abs(a.v_lateral), 0.1);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
}

#endif  // QUADMPC_SIM_GAIT_TESTS

}  // namespace
