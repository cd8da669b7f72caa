// quadmpcd's control tick, estimator, safety machine and MPC (MpcPlanner) driving the simulated
// robot over udp:// CAN, in lockstep on simulated time (tools/lockstep). The results depend on
// the code only, not on this machine's speed, so these are the closed-loop checks with tight
// figures; tests/daemon/daemon_sim_test.cpp runs the same as real-time processes.
#include "lockstep.hpp"
#include "lockstep_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "quadmpc/daemon/safety_machine.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

Options options(double duration) {
  static int instance = 0;
  Options o;
  o.config = test::source_path("config/q12.yaml");
  o.duration = duration;
  o.udp_port_base = 43000 + static_cast<int>(::getpid() % 400) * 20 + 4 * (instance++ % 5);
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  return o;
}

TEST(LockstepClosedLoop, StandsUpAndTheMpcHoldsTheBodyHeightFor10Seconds) {
  const Result r = run(options(13.0));
  // STAND_UP takes 2 s of joint PD, then the MPC (STAND) holds the commanded 0.285 m.
  const Window w = window(r, 3.0, 13.0, SafetyState::Stand);
  std::printf("MPC stand 10 s: height %.4f..%.4f m, tilt < %.4f rad, %d solves\n", w.z_min, w.z_max,
              w.tilt, r.solves);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.z_min - 0.285), 0.01);
  EXPECT_LT(std::abs(w.z_max - 0.285), 0.01);
  EXPECT_LT(w.tilt, 0.02);
  EXPECT_EQ(r.failed_solves, 0);
}

TEST(LockstepClosedLoop, TrotsAtTheCommandedVelocity) {
  Options o = options(14.0);
  o.events.push_back(locomote(3.0, 0.5, 0.0));
  const Result r = run(o);
  // 1 m/s² command ramp, then 8 s counted.
  const Window w = window(r, 6.0, 14.0, SafetyState::Locomote);
  std::printf(
      "trot 0.5 m/s: forward %.3f lateral %.3f m/s, yaw rate %.3f rad/s, height "
      "%.3f..%.3f m, tilt < %.3f\n",
      w.vx, w.vy, w.wz, w.z_min, w.z_max, w.tilt);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.vx - 0.5), 0.05);
  EXPECT_LT(std::abs(w.vy), 0.05);
  EXPECT_GT(w.z_min, 0.24);
  EXPECT_LT(w.tilt, 0.1);
}

TEST(LockstepClosedLoop, JointImpedanceModeTrotsToo) {
  // control.mode joint_impedance: the drivers' PD around the policy's reference, plus u_ff.
  Options o = options(12.0);
  o.settings.push_back("control.mode=joint_impedance");
  o.events.push_back(locomote(3.0, 0.5, 0.0));
  const Result r = run(o);
  const Window w = window(r, 6.0, 12.0, SafetyState::Locomote);
  std::printf("joint impedance trot 0.5 m/s: forward %.3f lateral %.3f m/s, height > %.3f m\n",
              w.vx, w.vy, w.z_min);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.vx - 0.5), 0.1);
  EXPECT_LT(std::abs(w.vy), 0.05);
  EXPECT_GT(w.z_min, 0.24);
}

TEST(LockstepClosedLoop, TurnsInPlace) {
  Options o = options(12.0);
  o.events.push_back(locomote(3.0, 0.0, 0.5));
  const Result r = run(o);
  const Window w = window(r, 6.0, 12.0, SafetyState::Locomote);
  std::printf("turn 0.5 rad/s: yaw rate %.3f rad/s, forward %.3f lateral %.3f m/s\n", w.wz, w.vx,
              w.vy);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.wz - 0.5), 0.05);
  EXPECT_LT(std::abs(w.vx), 0.1);
  EXPECT_LT(std::abs(w.vy), 0.1);
}

TEST(LockstepClosedLoop, RecoversFromA40NewtonLateralPushWhileTrotting) {
  Options o = options(14.0);
  o.events.push_back(locomote(3.0, 0.5, 0.0));
  o.events.push_back(lateralPush(8.0, 40.0));
  const Result r = run(o);
  const Window during = window(r, 8.0, 10.0, SafetyState::Locomote);
  const Window after = window(r, 10.0, 14.0, SafetyState::Locomote);
  double peak = 0.0;
  for (const auto& s : r.samples)
    if (s.t >= 8.0 && s.t < 10.0) peak = std::max(peak, std::abs(s.velocity.y()));
  std::printf("push: peak lateral %.3f m/s, tilt < %.3f; after: forward %.3f lateral %.3f\n", peak,
              during.tilt, after.vx, after.vy);
  EXPECT_TRUE(during.all_in_state && after.all_in_state) << transitions(r);
  EXPECT_GT(peak, 0.15);  // 4 N s on 12.7 kg is 0.31 m/s before the feet push back
  EXPECT_GT(during.z_min, 0.22);
  EXPECT_LT(during.tilt, 0.3);
  EXPECT_LT(std::abs(after.vx - 0.5), 0.07);
  EXPECT_LT(std::abs(after.vy), 0.07);
}

// The control computer blacks out (this project's VM host stops vCPUs for 20–130 ms about
// twice a second): 80 ms without a tick or a solve every 0.43 s, so the blackouts hit every
// phase of the 0.5 s gait. The drivers' hold gains (control.hold_kp/kd, shipped) keep the
// joints where they were; with pure torque (0, 0) the robot falls within a second or two. The
// policy and IMU age limits are those of the process tests (1 s): with the shipped 50 ms an
// 80 ms blackout damps, as it should on the robot.
Options blackouts(Options o) {
  o.settings.push_back("safety.max_policy_age_s=1.0");
  o.settings.push_back("imu.timeout_s=1.0");
  o.stall_every_s = 0.43;
  o.stall_s = 0.08;
  o.stall_from_s = 4.0;
  return o;
}

TEST(LockstepClosedLoop, TrotsThroughControlComputerBlackouts) {
  Options o = blackouts(options(12.0));
  o.events.push_back(locomote(3.0, 0.5, 0.0));
  const Result r = run(o);
  const Window w = window(r, 6.0, 12.0, SafetyState::Locomote);
  std::printf("trot with 80 ms blackouts: forward %.3f lateral %.3f m/s, height %.3f..%.3f m\n",
              w.vx, w.vy, w.z_min, w.z_max);
  EXPECT_GT(r.stalled_ticks, 900);
  EXPECT_EQ(r.low_ticks, 0);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.vx - 0.5), 0.1);
  EXPECT_GT(w.z_min, 0.2);
}

TEST(LockstepClosedLoop, WithoutHoldGainsTheBlackoutsFellTheRobot) {
  Options o = blackouts(options(8.0));
  o.settings.push_back("control.hold_kp=0");
  o.settings.push_back("control.hold_kd=0");
  o.events.push_back(locomote(3.0, 0.5, 0.0));
  const Result r = run(o);
  const Window w = window(r, 4.0, 8.0, SafetyState::Locomote);
  EXPECT_FALSE(w.all_in_state) << "the robot kept trotting: the test above shows nothing";
}

TEST(LockstepClosedLoop, ASilentMotorDampsWithinTheConfiguredFiveMilliseconds) {
  // The shipped 5 ms motor timeout, on simulated time: no machine stall can fake it here.
  Options o = options(6.0);
  Event silence;
  silence.t = 4.0;
  silence.kind = Event::Kind::SilenceMotor;
  silence.motor = 4;  // FR_thigh_joint
  o.events.push_back(silence);
  const Result r = run(o);
  double damped_at = -1.0;
  for (const auto& s : r.samples) {
    if (s.t >= 4.0 && s.state == static_cast<int>(SafetyState::Damping)) {
      damped_at = s.t;
      break;
    }
  }
  const std::string log = transitions(r);
  std::printf("silent motor at 4.000 s -> DAMPING at %.3f s\n", damped_at);
  ASSERT_GE(damped_at, 4.0) << log;
  // The last reply came at most one tick before the silence; the timeout is strict (> 5 ms),
  // and the tick that notices it is the one after: at most 5 ms + 2 ticks.
  EXPECT_LE(damped_at - 4.0, 0.005 + 0.002 + 1e-9) << log;
  EXPECT_NE(log.find("STAND -> DAMPING (motor timeout): motor 4 silent"), std::string::npos) << log;
  // Damping holds, and nothing else happens afterwards.
  EXPECT_EQ(r.samples.back().state, static_cast<int>(SafetyState::Damping));
}

TEST(LockstepClosedLoop, EStopDampsOnTheNextTick) {
  Options o = options(5.0);
  Event estop;
  estop.t = 4.0;
  estop.kind = Event::Kind::EStop;
  o.events.push_back(estop);
  const Result r = run(o);
  double damped_at = -1.0;
  for (const auto& s : r.samples) {
    if (s.state == static_cast<int>(SafetyState::Damping)) {
      damped_at = s.t;
      break;
    }
  }
  std::printf("e-stop at 4.000 s -> DAMPING at %.3f s\n", damped_at);
  EXPECT_NEAR(damped_at, 4.0, 0.0015) << transitions(r);
  EXPECT_NE(transitions(r).find("STAND -> DAMPING (e-stop)"), std::string::npos) << transitions(r);
}

}  // namespace
}  // namespace quadmpc::lockstep

namespace quadmpc::lockstep {
namespace {

// A synthetic foot record with a known answer: foot 0 stands twice (sliding 3 mm then 4 mm
// along a line, with a one-sample chatter contact between them that is too short to count);
// foot 1 stands once, still; feet 2 and 3 never touch. Mean = (3 + 4 + 0) / 3 mm.
TEST(LockstepSummary, FootSlipIsTheMeanHorizontalTravelPerStance) {
  std::vector<Sample> samples;
  const double dt = 0.001;
  for (int k = 0; k < 400; ++k) {
    Sample s;
    s.t = k * dt;
    // Foot 0: stance over ticks [0, 100) moving 3 mm in x, air in [100, 200) except a contact
    // at tick 150, stance over [200, 300) moving 4 mm in y,
    // then air. It also rises 1 cm in the air (height does not count).
    const bool stance0 = k < 100 || (k >= 200 && k < 300) || k == 150;
    s.foot_force_z[0] = stance0 ? 30.0 : 0.0;
    s.feet[0] = {3e-3 * std::min(k, 99) / 99.0, 4e-3 * std::clamp(k - 200, 0, 99) / 99.0,
                 stance0 ? 0.02 : 0.03};
    if (k == 150) s.feet[0].x() += 0.01;  // the chatter sample is far off: it must not count
    s.foot_force_z[1] = 30.0;
    s.feet[1] = {0.2, -0.1, 0.02};
    s.feet[2] = s.feet[3] = Eigen::Vector3d(0.0, 0.0, 0.1);
    samples.push_back(s);
  }
  int stances = 0;
  EXPECT_NEAR(meanFootSlip(samples, 1.0, 0.0, &stances), (0.003 + 0.004 + 0.0) / 3, 1e-12);
  EXPECT_EQ(stances, 3);
  // From t = 0.25 s on: the second stance's last 49 of 99 steps, and foot 1's remainder.
  EXPECT_NEAR(meanFootSlip(samples, 1.0, 0.25, &stances), (0.004 * 49 / 99 + 0.0) / 2, 1e-12);
  EXPECT_EQ(stances, 2);
  // A threshold above every force: no stance at all.
  EXPECT_TRUE(std::isnan(meanFootSlip(samples, 100.0, 0.0, &stances)));
  EXPECT_EQ(stances, 0);
}

TEST(LockstepSummary, AShortStandGivesEveryKeyOfTheJson) {
  const Result r = run(options(4.0));
  const Summary s = summarize(r);
  EXPECT_DOUBLE_EQ(s.standing_height, 0.2848);
  EXPECT_NEAR(s.mean_vx, 0.0, 0.01);
  EXPECT_NEAR(s.mean_vy, 0.0, 0.01);
  EXPECT_NEAR(s.mean_wz, 0.0, 0.01);
  EXPECT_NEAR(s.min_z, 0.285, 0.01);  // counted from the first STAND tick only
  EXPECT_LT(s.max_tilt, 0.02);
  EXPECT_EQ(s.failed_solves, r.failed_solves);
  ASSERT_GE(s.transitions.size(), 2u) << transitions(r);
  EXPECT_EQ(s.transitions[0], "OFF -> STAND_UP (operator request)");
  EXPECT_EQ(s.transitions[1], "STAND_UP -> STAND (stand-up complete)");
  EXPECT_EQ(s.stances, 4);  // every foot down from the stand-up's end to the run's
  EXPECT_GE(s.foot_slip_mm, 0.0);
  EXPECT_LT(s.foot_slip_mm, 5.0);
  const std::string json = toJson(s);
  for (const char* key : {"\"mean_vx\": ", "\"mean_vy\": ", "\"mean_wz\": ", "\"min_z\": ",
                          "\"max_tilt\": ", "\"standing_height\": 0.2848,",
                          "\"transitions\": [\"OFF -> STAND_UP (operator request)\", ",
                          "\"failed_solves\": ", "\"foot_slip_mm\": ", "\"stances\": 4"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
  std::printf("%s", json.c_str());
}

TEST(LockstepSummary, NeverStandingLeavesTheAfterStandUpFiguresNull) {
  Result r;
  Sample s;
  s.state = static_cast<int>(SafetyState::Off);
  r.samples.assign(10, s);
  r.duration = 0.01;
  r.transition_names = {"OFF -> OFF (refused)"};
  const std::string json = toJson(summarize(r));
  EXPECT_NE(json.find("\"min_z\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"foot_slip_mm\": null"), std::string::npos) << json;
  EXPECT_NE(json.find("[\"OFF -> OFF (refused)\"]"), std::string::npos) << json;
}

}  // namespace
}  // namespace quadmpc::lockstep

namespace quadmpc::lockstep {
namespace {

// solver.threads 2 with the parallel backward pass (issue 17), on simulated time: the same
// closed loop as one thread, sample for sample (the calc split by knots and the Riccati split by
// columns each give the serial numbers bit for bit on the MPC's factored Jacobians).
TEST(LockstepClosedLoop, TwoSolverThreadsTrotExactlyAsOne) {
  Options serial = options(8.0);
  serial.events.push_back(locomote(3.0, 0.5, 0.0));
  Options parallel = serial;
  parallel.udp_port_base += 2000;
  parallel.settings.push_back("solver.threads=2");
  parallel.settings.push_back("threads.solver.cpu=-1");
  parallel.settings.push_back("solver.parallel_riccati=on");
  const Result a = run(serial);
  const Result b = run(parallel);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  double largest = 0.0;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    largest = std::max(largest, (a.samples[k].position - b.samples[k].position).norm());
  }
  std::printf("2 solver threads vs 1: largest base position difference %.3g m\n", largest);
  EXPECT_EQ(largest, 0.0);
  const Window w = window(b, 5.0, 8.0, SafetyState::Locomote);
  EXPECT_TRUE(w.all_in_state) << transitions(b);
  EXPECT_LT(std::abs(w.vx - 0.5), 0.1);
}

}  // namespace
}  // namespace quadmpc::lockstep
