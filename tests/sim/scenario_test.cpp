// Scenario files: every event kind parses to what it says, examples in config/scenarios load,
// and mistakes are reported with the event and key.
#include <gtest/gtest.h>

#include <filesystem>

#include "quadmpc/sim/scenario.hpp"
#include "test_paths.hpp"

namespace quadmpc::sim {
namespace {

const SimConfig& q12() {
  static const SimConfig config = load_sim_config(quadmpc::test::source_path("config/q12.yaml"));
  return config;
}

std::string error_of(const std::string& yaml) {
  try {
    parse_scenario(yaml, q12(), "s.yaml");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(SimScenario, ParsesEveryEventKindInTimeOrder) {
  const Scenario s = parse_scenario(R"(
name: all
duration: 12
events:
  - at: 5
    push: {force: [10, 0, 0], torque: [0, 0, 1], duration: 0.2}
  - at: 1
    payload: {mass: 1.5}
  - at: 2
    motor_silent: {joint: FR_calf_joint}
  - at: 3
    motor_error: {joint: RL_hip_joint, code: coil-over-temperature}
  - at: 4
    frame_loss: {bus: RR, probability: 0.25}
  - at: 0.5
    gait_command: {mode: locomote, gait: trot, vx: 0.3, yaw_rate: 0.1, repeat_hz: 10, until: 4}
  - at: 6
    cmd_vel: {vx: -0.2}
  - at: 7
    estop: {reason: scenario}
  - at: 8
    stop: {}
  - at: 9
    render: {file: late.png, width: 320, azimuth: 90}
  - at: 10
    motor_heat: {joint: FL_calf_joint, rotor_c: 90}
  - at: 11
    motor_heat: {joint: RR_hip_joint, mos_c: 85.5}
)",
                                    q12(), "s.yaml");
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.duration, 12.0);
  ASSERT_EQ(s.events.size(), 12u);
  for (std::size_t i = 1; i < s.events.size(); ++i) EXPECT_LE(s.events[i - 1].at, s.events[i].at);
  const ScenarioEvent& gait = s.events[0];
  EXPECT_EQ(gait.kind, EventKind::kGaitCommand);
  EXPECT_EQ(gait.gait.mode, dds::Mode::kLocomote);
  EXPECT_EQ(gait.gait.gait, dds::Gait::kTrot);
  EXPECT_EQ(gait.velocity.vx, 0.3);
  EXPECT_EQ(gait.velocity.yaw_rate, 0.1);
  EXPECT_EQ(gait.repeat_hz, 10.0);
  EXPECT_EQ(gait.until, 4.0);
  EXPECT_EQ(s.events[1].kind, EventKind::kPayload);
  EXPECT_EQ(s.events[1].mass, 1.5);
  EXPECT_EQ(s.events[2].kind, EventKind::kMotorSilent);
  EXPECT_EQ(s.events[2].motor, static_cast<std::size_t>(q12().motors.find_joint("FR_calf_joint")));
  EXPECT_TRUE(s.events[2].silent);
  EXPECT_EQ(s.events[3].error, can::MotorStatus::kCoilOverTemperature);
  EXPECT_EQ(s.events[4].bus, 3u);
  EXPECT_EQ(s.events[4].probability, 0.25);
  EXPECT_EQ(s.events[5].force, Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(s.events[5].torque, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(s.events[5].duration, 0.2);
  EXPECT_EQ(s.events[6].kind, EventKind::kCmdVel);
  EXPECT_EQ(s.events[6].velocity.vx, -0.2);
  EXPECT_EQ(s.events[7].kind, EventKind::kEStop);
  EXPECT_TRUE(s.events[7].engage);
  EXPECT_EQ(s.events[7].reason, "scenario");
  EXPECT_EQ(s.events[8].kind, EventKind::kStop);
  EXPECT_EQ(s.events[9].kind, EventKind::kRender);
  EXPECT_EQ(s.events[9].file, "late.png");
  EXPECT_EQ(s.events[9].view.width, 320);
  EXPECT_EQ(s.events[9].view.height, 480);
  EXPECT_EQ(s.events[9].view.azimuth, 90.0);
  const ScenarioEvent& rotor = s.events[10];
  EXPECT_EQ(rotor.kind, EventKind::kMotorHeat);
  EXPECT_EQ(rotor.motor, static_cast<std::size_t>(q12().motors.find_joint("FL_calf_joint")));
  EXPECT_EQ(rotor.rotor_c, 90.0);
  EXPECT_FALSE(rotor.mos_c.has_value());  // unchanged
  const ScenarioEvent& mos = s.events[11];
  EXPECT_EQ(mos.kind, EventKind::kMotorHeat);
  EXPECT_EQ(mos.motor, static_cast<std::size_t>(q12().motors.find_joint("RR_hip_joint")));
  EXPECT_FALSE(mos.rotor_c.has_value());
  EXPECT_EQ(mos.mos_c, 85.5);
}

TEST(SimScenario, ErrorsNameTheEventAndKey) {
  EXPECT_NE(error_of("events:\n  - push: {force: [1, 0, 0], duration: 1}\n")
                .find("events[0].at: missing"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    jump: {}\n").find("unknown event kind"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_silent: {joint: tail}\n")
                .find("events[0].motor_silent.joint: no motor drives 'tail'"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    frame_loss: {bus: FL, probability: 2}\n")
                .find("events[0].frame_loss.probability"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_error: {joint: FL_hip_joint, code: grumpy}\n")
                .find("code"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_heat: {joint: tail, rotor_c: 90}\n")
                .find("events[0].motor_heat.joint: no motor drives 'tail'"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_heat: {joint: FL_hip_joint, rotor_c: 300}\n")
                .find("events[0].motor_heat.rotor_c: must be within [0, 255]"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_heat: {joint: FL_hip_joint, mos_c: -1}\n")
                .find("events[0].motor_heat.mos_c: must be within [0, 255]"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_heat: {joint: FL_hip_joint, mos_c: hot}\n")
                .find("events[0].motor_heat.mos_c: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    motor_heat: {joint: FL_hip_joint}\n")
                .find("events[0].motor_heat: expected rotor_c, mos_c or both"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    gait_command: {gait: gallop}\n").find("gallop"),
            std::string::npos);
  EXPECT_NE(error_of("events:\n  - at: 1\n    payload: {mass: 1}\n    stop: {}\n")
                .find("exactly one event kind"),
            std::string::npos);
  EXPECT_NE(
      error_of("events:\n  - at: 1\n    render: {file: ../up.png}\n").find("inside the output"),
      std::string::npos);
  EXPECT_NE(error_of("events: [\n").find("s.yaml"), std::string::npos);
  EXPECT_THROW(load_scenario("/nonexistent.yaml", q12()), ScenarioError);
}

TEST(SimScenario, TheExamplesLoad) {
  const auto dir = std::filesystem::path(quadmpc::test::source_path("config/scenarios"));
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(entry.path().string(), q12())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace quadmpc::sim
