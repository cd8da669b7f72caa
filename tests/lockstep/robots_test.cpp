// The daemon's control and MPC path, in lockstep with the simulator, on every robot of the
// project, judged by the same size-scaled figures: q12 (its hand-tuned config), pico (2.5 kg,
// Solo12-class, mesh-only collisions, its IMU the base link), lynx (13 kg, Go1-class, mirrored
// joint axes, a placeholder root inertia) and bison (45 kg, ANYmal-class, hind knees forward), with
// the configs quadmpc-setup wrote for them (config/<robot>.yaml; the step period tuned,
// config/robots/<robot>/README.md). Speeds and pushes scale with the robot: trot at 0.25·sqrt(g·h)
// within 10 %, push with 0.3·m·g for 0.1 s.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "lockstep.hpp"
#include "lockstep_test_support.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/safety_machine.hpp"
#include "quadmpc/dynamics/model.hpp"
#include "setup_program.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

struct Robot {
  std::string name;
  double trot_speed_tolerance;  // relative
};

std::ostream& operator<<(std::ostream& os, const Robot& r) {
  return os << r.name;
}

struct Scenario {
  Options options;
  double standing_height = 0.0, mass = 0.0;
};

Scenario setUp(const Robot& robot, double duration) {
  static int instance = 0;
  Scenario run;
  Options& o = run.options;
  o.config = test::source_path("config/" + robot.name + ".yaml");
  o.duration = duration;
  o.udp_port_base = 44000 + static_cast<int>(::getpid() % 300) * 20 + 4 * (instance++ % 5);
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  const daemon::DaemonConfig config = daemon::loadDaemonConfig(o.config);
  run.standing_height = config.robot.standing_height;
  run.mass = dynamics::totalMass(daemon::buildRobotModel(config));
  return run;
}

double trotSpeed(double h) {
  return 0.25 * std::sqrt(9.81 * h);
}

class LockstepRobots : public ::testing::TestWithParam<Robot> {};

TEST_P(LockstepRobots, StandsFiveSecondsWithinOneCentimetreOfTheStandingHeight) {
  const Scenario s = setUp(GetParam(), 8.0);
  const Result r = quadmpc::lockstep::run(s.options);
  const Window w = window(r, 3.0, 8.0, SafetyState::Stand);
  std::printf("%s stand: %.4f..%.4f m (standing height %.4f), tilt < %.4f\n",
              GetParam().name.c_str(), w.z_min, w.z_max, s.standing_height, w.tilt);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.z_min - s.standing_height), 0.01);
  EXPECT_LT(std::abs(w.z_max - s.standing_height), 0.01);
  EXPECT_LT(w.tilt, 0.02);
  EXPECT_EQ(r.failed_solves, 0);
}

TEST_P(LockstepRobots, TrotsTenSecondsAtASpeedScaledToItsSize) {
  Scenario s = setUp(GetParam(), 16.0);
  const double v = trotSpeed(s.standing_height);
  s.options.events.push_back(locomote(3.0, v, 0.0));
  const Result r = quadmpc::lockstep::run(s.options);
  const Window w = window(r, 6.0, 16.0, SafetyState::Locomote);
  std::printf("%s trot %.3f m/s: %.3f m/s (%+.1f %%), height %.3f..%.3f, tilt < %.3f\n",
              GetParam().name.c_str(), v, w.vx, 100.0 * (w.vx - v) / v, w.z_min, w.z_max, w.tilt);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.vx - v), GetParam().trot_speed_tolerance * v);
  EXPECT_GT(w.z_min, 0.85 * s.standing_height);
  EXPECT_LT(w.tilt, 0.1);
  EXPECT_EQ(r.failed_solves, 0);
}

TEST_P(LockstepRobots, TurnsInPlace) {
  Scenario s = setUp(GetParam(), 12.0);
  s.options.events.push_back(locomote(3.0, 0.0, 0.5));
  const Result r = quadmpc::lockstep::run(s.options);
  const Window w = window(r, 6.0, 12.0, SafetyState::Locomote);
  std::printf("%s turn 0.5 rad/s: %.3f rad/s, forward %.3f m/s\n", GetParam().name.c_str(), w.wz,
              w.vx);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.wz - 0.5), 0.05);
  EXPECT_LT(std::abs(w.vx), 0.1);
}

TEST_P(LockstepRobots, RecoversFromALateralPushScaledToItsMass) {
  Scenario s = setUp(GetParam(), 12.0);
  s.options.events.push_back(locomote(3.0, trotSpeed(s.standing_height), 0.0));
  const Event push = lateralPush(7.0, 0.3 * s.mass * 9.81);
  s.options.events.push_back(push);
  const Result r = quadmpc::lockstep::run(s.options);
  const Window after = window(r, 7.0, 12.0, SafetyState::Locomote);
  std::printf("%s push %.0f N: height > %.3f, tilt < %.3f\n", GetParam().name.c_str(),
              push.force.y(), after.z_min, after.tilt);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.8 * s.standing_height);
  EXPECT_LT(after.tilt, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Robots, LockstepRobots,
                         ::testing::Values(Robot{"q12", 0.1}, Robot{"pico", 0.1},
                                           Robot{"lynx", 0.1}, Robot{"bison", 0.1}),
                         [](const auto& p) { return p.param.name; });

// CubeMars drivers end to end: quadmpc-setup writes pico with AK60-6 motors (replies on 0x000,
// routed by the driver ID in byte 0), the simulator's drivers answer in the AK layout, and the
// daemon stands the robot on them.
TEST(LockstepCubeMars, PicoStandsOnAk606Motors) {
  setup::SetupOptions o;
  o.urdf = test::source_path("config/robots/pico/robot.urdf");
  o.out_dir =
      (std::filesystem::temp_directory_path() / ("quadmpc-cubemars-" + std::to_string(::getpid())))
          .string();
  o.name = "pico-ak";
  o.motor_model = "AK60-6";
  o.force = true;
  const std::string config = setup::runSetup(o).config_path;
  Options run_options;
  run_options.config = config;
  run_options.duration = 6.0;
  run_options.udp_port_base = 45000 + static_cast<int>(::getpid() % 300) * 4;
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  run_options.events.push_back(stand);
  const double h = daemon::loadDaemonConfig(config).robot.standing_height;
  const Result r = run(run_options);
  const Window w = window(r, 3.0, 6.0, SafetyState::Stand);
  std::printf("pico on AK60-6: %.4f..%.4f m (standing height %.4f)\n", w.z_min, w.z_max, h);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_LT(std::abs(w.z_min - h), 0.01);
}

}  // namespace
}  // namespace quadmpc::lockstep
