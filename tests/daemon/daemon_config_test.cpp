// DaemonConfig: the shipped config passes; each broken variant (written by the test from the
// shipped one with one edit) fails with a message naming the file, the key and the reason.
#include "quadmpc/daemon/daemon_config.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "quadmpc/daemon/mpc_planner.hpp"
#include "quadmpc/daemon/robot_scale.hpp"
#include "quadmpc/dynamics/urdf.hpp"
#include "test_paths.hpp"

namespace quadmpc::daemon {
namespace {

std::string shippedText() {
  std::ifstream in(test::source_path("config/q12.yaml"));
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  // The copy lives in a temporary folder: point it at the source tree's URDF.
  const std::string rel = "urdf: robots/q12/robot.urdf";
  const auto at = text.find(rel);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, rel.size(), "urdf: " + test::source_path("config/robots/q12/robot.urdf"));
  return text;
}

std::string writeConfig(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("quadmpcd-config-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

// Replaces the one occurrence of `from` (which must occur exactly once).
std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << "not unique: " << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string errorsOf(const std::string& path, const std::vector<std::string>& overrides = {}) {
  try {
    loadDaemonConfig(path, overrides);
  } catch (const DaemonConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonConfig, TheShippedConfigIsValid) {
  const auto c = loadDaemonConfig(test::source_path("config/q12.yaml"));
  EXPECT_EQ(c.motors.motors.size(), 12u);
  EXPECT_EQ(c.control.mode, ControlMode::Torque);
  EXPECT_DOUBLE_EQ(c.control.rate_hz, 1000.0);
  EXPECT_DOUBLE_EQ(c.safety.motor_timeout_s, 0.005);
  EXPECT_EQ(c.solver.knots, 50);
  EXPECT_DOUBLE_EQ(c.solver.dt, 0.01);
  EXPECT_DOUBLE_EQ(c.solver.weights.swing_foot, 1000.0);
  EXPECT_EQ(c.threads.control.priority, 80);
  EXPECT_EQ(c.gaits.gait, "trot");
  EXPECT_LT(c.gaits.capture_gain, 0.0);  // √(h/g)
  EXPECT_DOUBLE_EQ(c.gaits.max_step, 0.2);
  EXPECT_DOUBLE_EQ(c.control.hold_kp, 20.0);
  EXPECT_DOUBLE_EQ(c.solver.max_duty_cycle, 0.8);
  EXPECT_DOUBLE_EQ(c.commands.velocity_decay_s, 0.2);
  EXPECT_DOUBLE_EQ(c.safety.sitting_joints.at("RR_calf_joint"), -2.6);
}

TEST(DaemonConfig, TheCommentedExampleIsValid) {
  const auto c = loadDaemonConfig(test::source_path("config/examples/quadmpcd-commented.yaml"));
  EXPECT_EQ(c.motors.motors.size(), 12u);
  EXPECT_DOUBLE_EQ(c.safety.joint_limits.at("FL_hip_joint")[1], 0.8);
  EXPECT_EQ(c.threads.control.cpu, 1);
}

TEST(DaemonConfig, TheControlCoreConfigFollowsTheModelsJointOrder) {
  const auto c = loadDaemonConfig(test::source_path("config/q12.yaml"));
  const auto model = dynamics::buildModelFromUrdf(c.robot.urdf_path);
  const auto cc = makeControlCoreConfig(c, model);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& name = model.joint_names[j];
    EXPECT_DOUBLE_EQ(cc.safety.standing_pose[j], c.robot.standing_joints.at(name)) << name;
    EXPECT_DOUBLE_EQ(cc.safety.joint_lower[j], model.lower_position_limit[j]) << name;
  }
  // The URDF's thigh limits are [-0.686, 4.501]; calves sit at -2.6, hips at their stand (0).
  const int calf = model.jointId("RL_calf_joint"), hip = model.jointId("RL_hip_joint");
  EXPECT_DOUBLE_EQ(cc.safety.sitting_pose[calf], -2.6);
  EXPECT_DOUBLE_EQ(cc.safety.sitting_pose[hip], 0.0);
  EXPECT_EQ(cc.safety.motor_timeout_ns, 5'000'000);
  EXPECT_EQ(cc.evaluator.max_policy_age_ns, 50'000'000);
}

TEST(DaemonConfig, BusOverridesReplaceTheSpec) {
  const auto c = loadDaemonConfig(test::source_path("config/q12.yaml"),
                                  {"FL=udp://127.0.0.1:47001", "RR=vcan3"});
  EXPECT_EQ(c.motors.buses[c.motors.find_bus("FL")].spec, "udp://127.0.0.1:47001");
  EXPECT_EQ(c.motors.buses[c.motors.find_bus("RR")].spec, "vcan3");
  EXPECT_EQ(c.motors.buses[c.motors.find_bus("FR")].spec, "can1");
}

struct BrokenCase {
  const char* name;
  const char* from;
  const char* to;
  std::vector<const char*> expected;  // substrings of the error text
};

TEST(DaemonConfig, EachBrokenConfigGivesItsSpecificMessage) {
  const std::string base = shippedText();
  const std::vector<BrokenCase> cases = {
      {"unknown-joint",
       "  - joint: FL_hip_joint\n",
       "  - joint: FL_hipp_joint\n",
       {"motors (FL_hipp_joint): joint 'FL_hipp_joint' is not an actuated joint of the URDF",
        "motors: joint 'FL_hip_joint' has no motor"}},
      {"joint-without-motor",
       "  - joint: RR_calf_joint\n    bus: RR\n    can_id: 0x03\n    master_id: 0x13\n"
       "    model: DM-J8009\n    sign: 1\n    zero_offset: 0.0\n    gear_ratio: 1.0\n",
       "",
       {"motors: joint 'RR_calf_joint' has no motor"}},
      {"duplicate-can-id",
       "  - joint: FR_thigh_joint\n    bus: FR\n    can_id: 0x02",
       "  - joint: FR_thigh_joint\n    bus: FR\n    can_id: 0x01",
       {"motors (FR_thigh_joint): ID 0x001 on bus FR is already used by FR_hip_joint"}},
      {"bus-over-budget",
       "    spec: can2\n    bitrate: 1000000\n    load_limit: 0.85",
       "    spec: can2\n    bitrate: 1000000\n    load_limit: 0.5",
       {"buses (RL): over its load budget of 50 %", "81.0 %"}},
      {"limit-beyond-motor-range",
       "  # joint_limits: { FL_calf_joint: [-2.6, -0.9] }",
       "  joint_limits: { FL_calf_joint: [-13.0, -0.9] }",
       {"safety.joint_limits.FL_calf_joint: limit -13.", "beyond its position range +-12.5"}},
      {"gain-beyond-motor-range",
       "  pd_kp: 250.0 ",
       "  pd_kp: 600.0 ",
       {"safety.pd_kp: 600 at joint", "beyond its range 500"}},
      {"torque-beyond-motor-range",
       "  torque_limit: 20.0 ",
       "  torque_limit: 60.0 ",
       {"control.torque_limit: 60 N m is beyond joint", "motor range 54 N m"}},
      {"nan",
       "  max_tilt_rad: 0.8 ",
       "  max_tilt_rad: .nan ",
       {"safety.max_tilt_rad: nan is not a finite number"}},
      {"negative-rate",
       "  status_rate_hz: 20 ",
       "  status_rate_hz: -20 ",
       {"telemetry.status_rate_hz: -20 is outside [1, 1000]"}},
      {"not-a-number",
       "  knots: 50 ",
       "  knots: fifty ",
       {"solver.knots: 'fifty' is not a number"}},
      {"unknown-key",
       "  motor_timeout_s: 0.005 ",
       "  motor_timeout: 0.005 ",
       {"safety.motor_timeout: unknown key"}},
      {"bad-mode",
       "  mode: torque ",
       "  mode: position ",
       {"control.mode: 'position' is neither 'torque' nor 'joint_impedance'"}},
      {"standing-pose-outside-limits",
       "      FL_calf_joint: -1.8\n",
       "      FL_calf_joint: 0.5\n",
       {"robot.standing_pose.joints.FL_calf_joint: 0.5 is outside the joint's limits"}},
      {"unknown-foot",
       "feet: [FL_foot, FR_foot, RL_foot, RR_foot]",
       "feet: [FL_foot, FR_foot, RL_foot, RR_toe]",
       {"robot.feet: 'RR_toe' is not a frame of the URDF"}},
      {"missing-urdf", "robot.urdf  #", "robot.nothing  #", {"robot.urdf: cannot load"}},
      {"hold-gain-beyond-motor-range",
       "  hold_kp: 20.0 ",
       "  hold_kp: 900.0 ",
       {"control.hold_kp: 900 at joint", "beyond its range 500"}},
      {"duty-cycle",
       "  max_duty_cycle: 0.8 ",
       "  max_duty_cycle: 1.5 ",
       {"solver.max_duty_cycle: 1.5 is outside [0.1, 1]"}},
      {"step-too-long",
       "  max_step: 0.2 ",
       "  max_step: 2.0 ",
       {"gaits.max_step: 2 is outside [0.01, 0.5]"}},
      // YAML allows a map or a list as a key; they used to escape as YAML::BadConversion and
      // end quadmpcd with an uncaught exception (found by fuzz_daemon_config).
      {"complex-key",
       "    base_orientation: 100.0\n",
       "    ? [base_orientation]\n    : 100.0\n",
       {"solver.weights.[base_orientation]: unknown key"}},
      {"complex-key-in-a-motor",
       "  - joint: FL_hip_joint\n",
       "  - ? {joint: FL_hip_joint}\n    : 1\n    joint: FL_hip_joint\n",
       {"a key must be a name, not a YAML map or list"}},
      {"complex-section-name",
       "\nmotors:\n",
       "\n? [imu]\n: 1\nmotors:\n",
       {"[imu]: unknown section"}},
      {"foot-not-a-name",
       "feet: [FL_foot, FR_foot, RL_foot, RR_foot]",
       "feet: [FL_foot, FR_foot, RL_foot, {RR: foot}]",
       {"robot.feet: entry 4 must be a link name"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string text = edit(base, c.from, c.to);
    const auto path = writeConfig(c.name, text);
    const auto errors = errorsOf(path);
    ASSERT_FALSE(errors.empty()) << "accepted";
    for (const char* e : c.expected) {
      EXPECT_NE(errors.find(e), std::string::npos) << "expected: " << e << "\ngot:\n" << errors;
    }
    // Every line names the file first.
    std::istringstream lines(errors);
    for (std::string line; std::getline(lines, line);) {
      EXPECT_EQ(line.rfind(path + ": ", 0), 0u) << line;
    }
  }
}

TEST(DaemonConfig, BadBusOverridesAreNamed) {
  const auto path = test::source_path("config/q12.yaml");
  EXPECT_NE(errorsOf(path, {"XX=udp://127.0.0.1:1"})
                .find("--bus XX=udp://127.0.0.1:1: no bus named 'XX'"),
            std::string::npos);
  EXPECT_NE(errorsOf(path, {"FL"}).find("--bus FL: expected NAME=SPEC"), std::string::npos);
}

TEST(DaemonConfig, SettingsReplaceOneValueAndAreValidatedLikeTheFile) {
  const auto path = test::source_path("config/q12.yaml");
  const auto c = loadDaemonConfig(path, {}, {"safety.motor_timeout_s=0.2", "solver.knots=20"});
  EXPECT_DOUBLE_EQ(c.safety.motor_timeout_s, 0.2);
  EXPECT_EQ(c.solver.knots, 20);
  EXPECT_EQ(c.motors.motors[1].can_id, 0x02u);  // the rest survives the round trip
  const auto bad = [&](const std::string& s) {
    try {
      loadDaemonConfig(path, {}, {s});
    } catch (const DaemonConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(bad("safety.motor_timeout_s=-1").find("safety.motor_timeout_s: -1 is outside"),
            std::string::npos);
  EXPECT_NE(bad("nosuch.key=1").find("--set nosuch.key=1: no map 'nosuch'"), std::string::npos);
  // A map below a section is made when missing, and a misspelt one is the section's unknown key.
  EXPECT_DOUBLE_EQ(loadDaemonConfig(path, {}, {"gaits.pronk.period=0.4"}).gaits.period[5], 0.4);
  EXPECT_NE(bad("gaits.pronkk.period=0.4").find("gaits.pronkk: unknown key"), std::string::npos);
  EXPECT_NE(bad("safety.sitting_pose=1").find("is not a single value"), std::string::npos);
  EXPECT_NE(bad("safety").find("expected KEY=VALUE"), std::string::npos);
}

TEST(DaemonConfig, UnreadableAndNonYamlFilesAreErrors) {
  EXPECT_NE(errorsOf("/nonexistent/q12.yaml").find("cannot read the file"), std::string::npos);
  const auto path = writeConfig("not-yaml", "robot: [unclosed\n");
  EXPECT_NE(errorsOf(path).find("not valid YAML"), std::string::npos);
}

}  // namespace
}  // namespace quadmpc::daemon

namespace quadmpc::daemon {
namespace {

// Cuts [from, to) out of text (both must occur, `to` after `from`).
std::string cut(std::string text, const std::string& from, const std::string& to) {
  const auto a = text.find(from);
  const auto b = text.find(to, a);
  EXPECT_NE(a, std::string::npos) << from;
  EXPECT_NE(b, std::string::npos) << to;
  if (a != std::string::npos && b != std::string::npos) text.erase(a, b - a);
  return text;
}

// A config that leaves the size-dependent gait and command keys out gets them scaled to its
// standing height h (here 0.5 m instead of q12's 0.2848), not q12's numbers.
TEST(DaemonConfig, SizeDependentDefaultsScaleWithTheStandingHeight) {
  std::string text =
      edit(shippedText(), "base_position: [0.0, 0.0, 0.2848]", "base_position: [0.0, 0.0, 0.5]");
  text = cut(text, "commands:\n", "# Gait defaults");
  for (const char* key :
       {"  step_period: 0.5", "  step_height: 0.11", "  body_height: 0.285", "  max_step: 0.2 "})
    text = edit(text, key, "");
  const auto c = loadDaemonConfig(writeConfig("scaled", text));
  const double h = 0.5, g = 9.81;
  EXPECT_DOUBLE_EQ(c.gaits.body_height, h);
  EXPECT_DOUBLE_EQ(c.gaits.step_height, 0.385 * h);
  EXPECT_DOUBLE_EQ(c.gaits.max_step, 0.7 * h);
  EXPECT_DOUBLE_EQ(c.gaits.step_period, 3.0 * std::sqrt(h / g));
  EXPECT_DOUBLE_EQ(c.commands.max_forward_speed, 0.6 * std::sqrt(g * h));
  EXPECT_DOUBLE_EQ(c.commands.max_body_height, 1.4 * h);
  EXPECT_DOUBLE_EQ(c.commands.max_step_height, 0.5 * h);
  EXPECT_GT(c.gaits.step_period, c.commands.min_step_period);
  EXPECT_LT(c.gaits.step_period, c.commands.max_step_period);
  // The factors reproduce q12's shipped limits at its own height (within rounding).
  const auto q12 = commandLimitsFor(0.2848);
  EXPECT_NEAR(q12.max_forward_speed, 1.0, 0.01);
  EXPECT_NEAR(q12.max_body_height, 0.40, 0.01);
  EXPECT_NEAR(gaitDefaultsFor(0.2848).step_height, 0.11, 0.001);
  EXPECT_NEAR(gaitDefaultsFor(0.2848).max_step, 0.2, 0.001);
}

TEST(DaemonConfig, KeysWithoutARobotIndependentDefaultAreRequired) {
  const std::string base = shippedText();
  EXPECT_NE(errorsOf(writeConfig("no-pd-kp", edit(base, "  pd_kp: 250.0", "")))
                .find("safety.pd_kp: missing"),
            std::string::npos);
  EXPECT_NE(errorsOf(writeConfig("no-damping", edit(base, "  damping_kd: 2.0", "")))
                .find("safety.damping_kd: missing"),
            std::string::npos);
  EXPECT_NE(errorsOf(writeConfig("no-base-position",
                                 edit(base, "    base_position: [0.0, 0.0, 0.2848]\n", "")))
                .find("robot.standing_pose.base_position: missing"),
            std::string::npos);
  const std::string impedance =
      edit(edit(base, "  mode: torque ", "  mode: joint_impedance "), "  impedance_kp: 20.0", "");
  EXPECT_NE(
      errorsOf(writeConfig("no-impedance-kp", impedance)).find("control.impedance_kp: missing"),
      std::string::npos);
  // In torque mode the impedance gains are not needed.
  EXPECT_EQ(errorsOf(writeConfig("torque-no-impedance", edit(base, "  impedance_kp: 20.0", ""))),
            "");
}

TEST(DaemonConfig, WithoutATorqueLimitEachJointGetsItsUrdfEffortLimit) {
  const auto path =
      writeConfig("no-torque-limit", edit(shippedText(), "  torque_limit: 20.0 ", ""));
  const auto c = loadDaemonConfig(path);
  EXPECT_EQ(c.control.torque_limit, 0.0);
  const auto model = dynamics::buildModelFromUrdf(c.robot.urdf_path);
  const auto cc = makeControlCoreConfig(c, model);
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_DOUBLE_EQ(cc.evaluator.torque_limit[j], model.effort_limit[j]) << j;
}

// The estimator section left out: the contact check is half of each foot's weight and the
// noises scale with the leg length from the kinematics; q12's own section reproduces the
// numbers it was tuned with (15 N, 5 mm).
TEST(DaemonConfig, EstimatorDefaultsScaleWithTheRobot) {
  const auto shipped = loadDaemonConfig(test::source_path("config/q12.yaml"));
  const auto model = dynamics::buildModelFromUrdf(shipped.robot.urdf_path);
  const RobotScale scale =
      robotScale(model, standingState(shipped, model).head(model.nq), shipped.robot.feet);
  EXPECT_NEAR(scale.mass, 12.72, 1e-9);
  EXPECT_DOUBLE_EQ(scale.standing_height, 0.2848);
  EXPECT_GT(scale.leg_length, 0.2);
  EXPECT_LT(scale.leg_length, 2 * 0.213);
  std::printf("q12: mass %.3f kg, leg length %.4f m\n", scale.mass, scale.leg_length);

  const auto tuned = makeControlCoreConfig(shipped, model);
  EXPECT_NEAR(tuned.estimator.contact_force_ratio * scale.footWeight(), 15.0, 1e-9);
  EXPECT_DOUBLE_EQ(tuned.estimator.foot_position_noise, 0.005);

  const auto c = loadDaemonConfig(
      writeConfig("no-estimator", cut(shippedText(), "estimator:\n", "# Scheduling.")));
  const auto cc = makeControlCoreConfig(c, model);
  EXPECT_DOUBLE_EQ(cc.estimator.contact_force_ratio, 0.5);
  EXPECT_DOUBLE_EQ(cc.estimator.foot_position_noise, 0.012 * scale.leg_length);
  EXPECT_DOUBLE_EQ(cc.estimator.foot_height_noise, 0.012 * scale.leg_length);
  EXPECT_DOUBLE_EQ(cc.estimator.foot_stance_noise, 0.005 * scale.leg_length);
  EXPECT_DOUBLE_EQ(cc.estimator.foot_velocity_noise, 0.12 * scale.leg_length);
  EXPECT_DOUBLE_EQ(cc.estimator.foot_swing_noise, 25.0 * scale.leg_length);
  // Twice the legs, twice the noises.
  EXPECT_DOUBLE_EQ(estimatorSettingsFor(c.estimator, 2.0 * scale.leg_length).foot_position_noise,
                   2.0 * cc.estimator.foot_position_noise);
}

}  // namespace
}  // namespace quadmpc::daemon

namespace quadmpc::daemon {
namespace {

// solver.method and the constraint options (issue 16): validated with the key named.
TEST(DaemonConfig, SolverMethodAndConstraintOptionsAreValidated) {
  const auto path = test::source_path("config/q12.yaml");
  const auto c =
      loadDaemonConfig(path, {},
                       {"solver.method=proxddp", "solver.constraints.cone_facets=8",
                        "solver.constraints.torque_limits=true", "solver.proxddp.mu_init=0.5",
                        "solver.proxddp.multiplier_step=0.25"});
  EXPECT_EQ(c.solver.method, SolverMethod::kProxDdp);
  EXPECT_EQ(c.solver.constraints.cone_facets, 8);
  EXPECT_TRUE(c.solver.constraints.torque_limits);
  EXPECT_DOUBLE_EQ(c.solver.proxddp.mu_init, 0.5);
  EXPECT_DOUBLE_EQ(c.solver.proxddp.multiplier_step, 0.25);
  const auto bad = [&](const std::string& s) {
    try {
      loadDaemonConfig(path, {}, {s});
    } catch (const DaemonConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(
      bad("solver.method=ipopt").find("solver.method: 'ipopt' is not fddp, box-fddp or proxddp"),
      std::string::npos);
  EXPECT_NE(
      bad("solver.constraints.cone_facets=2").find("solver.constraints.cone_facets: 2 is outside"),
      std::string::npos);
  EXPECT_NE(
      bad("solver.constraints.hard_cone=true").find("solver.constraints.hard_cone: unknown key"),
      std::string::npos);
  EXPECT_NE(bad("solver.proxddp.mu_min=10").find("solver.proxddp.mu_min (10) exceeds mu_init"),
            std::string::npos);
  EXPECT_NE(bad("solver.proxddp.multiplier_step=nan").find("solver.proxddp.multiplier_step"),
            std::string::npos);
}

// Thread stacks: the defaults, a setting, and sizes out of range (64 kB .. 64 MB) refused by
// name.
TEST(DaemonConfig, ThreadStacksHaveDefaultsAndARange) {
  const auto path = test::source_path("config/q12.yaml");
  const DaemonConfig c = loadDaemonConfig(path);
  EXPECT_EQ(c.threads.control.stack_kb, 256);
  EXPECT_EQ(c.threads.io.stack_kb, 512);
  EXPECT_EQ(c.threads.solver.stack_kb, 1024);
  EXPECT_EQ(c.threads.library_stack_kb, 256);
  EXPECT_EQ(loadDaemonConfig(path, {}, {"threads.solver.stack_kb=2048"}).threads.solver.stack_kb,
            2048);
  for (const char* setting : {"threads.control.stack_kb=8", "threads.library_stack_kb=100000"}) {
    try {
      loadDaemonConfig(path, {}, {setting});
      ADD_FAILURE() << setting << " was accepted";
    } catch (const DaemonConfigError& e) {
      const std::string key = std::string(setting).substr(0, std::string(setting).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

// solver.parallel_riccati (issue 17): auto by default, on and off, anything else refused.
TEST(DaemonConfig, ParallelRiccatiIsAutoOnOrOff) {
  const auto path = test::source_path("config/q12.yaml");
  // A team of solver threads needs more than the one CPU the shipped configs pin the solver to.
  try {
    loadDaemonConfig(path, {}, {"solver.threads=2"});
    ADD_FAILURE() << "solver.threads 2 on a solver pinned to one CPU was accepted";
  } catch (const DaemonConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.threads is 2 but threads.solver.cpu pins the "
                                         "solver, and with it its whole OpenMP team, to CPU 1"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(
      loadDaemonConfig(path, {}, {"solver.threads=2", "threads.solver.cpu=-1"}).solver.threads, 2);
  EXPECT_EQ(loadDaemonConfig(path).solver.parallel_riccati, ParallelRiccatiSetting::kAuto);
  EXPECT_EQ(loadDaemonConfig(path, {}, {"solver.parallel_riccati=on"}).solver.parallel_riccati,
            ParallelRiccatiSetting::kOn);
  EXPECT_EQ(loadDaemonConfig(path, {}, {"solver.parallel_riccati=off"}).solver.parallel_riccati,
            ParallelRiccatiSetting::kOff);
  for (const char* bad : {"solver.parallel_riccati=yes", "solver.parallel_riccati=2"}) {
    try {
      loadDaemonConfig(path, {}, {bad});
      ADD_FAILURE() << bad << " was accepted";
    } catch (const DaemonConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("solver.parallel_riccati: '"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("is not auto, on or off"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace quadmpc::daemon
