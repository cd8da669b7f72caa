// The simulated robot in closed loop, in this process but through the real udp:// buses: a
// controller (the test) drives the emulated motors with DaMiao MIT frames, in lockstep with the
// physics, and the robot must do what the q12 geometry says it does.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "alloc_counter.hpp"
#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/damiao_mit_codec.hpp"
#include "quadmpc/sim/scenario.hpp"
#include "sim_test_support.hpp"

namespace quadmpc::sim {
namespace {

using test::Controller;
using test::poll_expected;
using test::serve_expected;

double tilt(const Eigen::Quaterniond& q) {
  // Angle between the base's z axis and the world's.
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

double vertical_foot_force(const GroundTruth& g) {
  double sum = 0.0;
  for (const auto& f : g.foot_forces) sum += f.z();
  return sum;
}

// One controller cycle then one physics step: commands out, the simulation answers them,
// the controller reads the replies.
void cycle(Simulation& sim, Controller& controller, const std::map<std::string, double>& q_des,
           double kp, double kd, std::size_t silent_motors = 0) {
  const std::size_t sent = controller.send_pd(q_des, kp, kd);
  ASSERT_EQ(sent, sim.motor_count());
  ASSERT_EQ(serve_expected(sim, sent), sent);
  ASSERT_EQ(poll_expected(controller, sent - silent_motors), sent - silent_motors);
  sim.step();
}

void enable_all(Simulation& sim, Controller& controller) {
  const std::size_t sent = controller.send_special(can::SpecialCommand::kEnable);
  ASSERT_EQ(serve_expected(sim, sent), sent);
  ASSERT_EQ(poll_expected(controller, sent), sent);
  for (std::size_t i = 0; i < sim.motor_count(); ++i) ASSERT_TRUE(sim.motor(i).enabled()) << i;
}

TEST(SimClosedLoop, PassiveDropSettlesOnTheTrunk) {
  // Nobody enables the motors: the legs fold and the trunk's box (0.114 m high, centred on the
  // base frame) comes to rest on the ground.
  SimConfig config = test::q12_on_udp();
  config.simulator.initial_height_offset = 0.05;
  Simulation sim(config);
  while (sim.time() < 3.0) sim.step();
  const GroundTruth g = sim.compute_ground_truth();
  EXPECT_NEAR(g.position.z(), test::kTrunkHalfHeight, 0.002);
  EXPECT_LT(tilt(g.orientation), 0.02);
  EXPECT_LT(g.linear_velocity.norm(), 1e-3);
  EXPECT_LT(g.angular_velocity.norm(), 1e-2);
  for (std::size_t i = 0; i < sim.motor_count(); ++i) {
    EXPECT_FALSE(sim.motor(i).enabled());
    EXPECT_EQ(sim.motor(i).output_torque(), 0.0);
  }
}

TEST(SimClosedLoop, PdStandThroughTheCanPathHoldsTheStandingPose) {
  SimConfig config = test::q12_on_udp();
  config.simulator.initial_height_offset = 0.02;  // dropped onto its feet
  Simulation sim(config);
  Controller controller(config);
  const auto& pose = config.robot.standing_pose.joints;
  const std::filesystem::path logs =
      std::filesystem::temp_directory_path() / ("quadmpc-sim-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(logs);
  sim.start_candump_logs(logs.string(), 1000.0);

  enable_all(sim, controller);
  const double kp = 200.0, kd = 3.0;
  double worst_height_error = 0.0;
  while (sim.time() < 4.0) {
    cycle(sim, controller, pose, kp, kd);
    if (::testing::Test::HasFatalFailure()) return;
    if (sim.time() > 1.0) {
      const GroundTruth g = sim.compute_ground_truth();
      worst_height_error =
          std::max(worst_height_error, std::abs(g.position.z() - test::kStandingHeight));
      ASSERT_LT(tilt(g.orientation), 0.03) << "t = " << sim.time();
    }
  }
  // Sag under 12.72 kg at kp = 200 is a few millimetres (calf torque ~5 N m).
  EXPECT_LT(worst_height_error, 0.01);
  const GroundTruth g = sim.compute_ground_truth();
  EXPECT_NEAR(vertical_foot_force(g), test::kTotalMass * test::kGravity,
              0.03 * test::kTotalMass * test::kGravity);
  EXPECT_LT(g.linear_velocity.norm(), 0.01);

  // What the controller reads is the simulated joint, quantized by the 16-bit position field
  // (25 rad over 65535 steps) and the 12-bit velocity field (90 rad/s over 4095 steps).
  const Eigen::VectorXd q = sim.joint_positions();
  for (std::size_t i = 0; i < sim.motor_count(); ++i) {
    const std::string& joint = config.motors.motors[i].joint;
    const can::MotorFeedbackSlot& fb = controller.feedback(joint);
    EXPECT_EQ(fb.joint.status, can::MotorStatus::kEnabled) << joint;
    EXPECT_NEAR(fb.joint.position, q[static_cast<Eigen::Index>(i)], 25.0 / 65535.0) << joint;
    EXPECT_NEAR(fb.joint.position, pose.at(joint), 0.05) << joint;
  }

  // The candump logs hold every frame: per bus, one enable and one command per cycle for each
  // of its 3 motors, each answered.
  sim.flush_logs();
  std::size_t cycles = static_cast<std::size_t>(std::lround(sim.time() / sim.timestep()));
  for (const auto& bus : config.motors.buses) {
    std::ifstream in(logs / (bus.name + ".log"));
    ASSERT_TRUE(in) << bus.name;
    can::CandumpReader reader(in);
    std::size_t commands = 0, feedback = 0;
    while (auto record = reader.next()) {
      EXPECT_EQ(record->interface, bus.name);
      EXPECT_GE(record->time(), 1000.0);
      if (record->frame.id >= 0x11) {
        ++feedback;
      } else {
        ++commands;
      }
    }
    EXPECT_EQ(commands, 3 * (cycles + 1)) << bus.name;
    EXPECT_EQ(feedback, commands) << bus.name;
  }
  std::filesystem::remove_all(logs);
}

TEST(SimClosedLoop, MotorThatStopsHearingCommandsDisablesItselfAndReportsStatusZero) {
  SimConfig config = test::q12_on_udp();
  config.simulator.motors.can_timeout_s = 0.1;
  Simulation sim(config);
  Controller controller(config);
  enable_all(sim, controller);
  const auto& pose = config.robot.standing_pose.joints;
  while (sim.time() < 0.3) cycle(sim, controller, pose, 200.0, 3.0);

  // From now on the controller talks to the front-left hip and thigh only, frame by frame on
  // the raw bus, and not to the front-left calf.
  const std::size_t fl = static_cast<std::size_t>(config.motors.find_bus("FL"));
  const int calf = config.motors.find_joint("FL_calf_joint");
  ASSERT_GE(calf, 0);
  can::CanBus& raw = controller.bus(fl).bus();
  can::DamiaoMitCodec codec(config.motors.motors[static_cast<std::size_t>(calf)].ranges);
  std::array<can::CanFrame, 2> frames;
  codec.encode_command(0x01, {0.0, 0.0, 200.0, 3.0, 0.0}, frames[0]);
  codec.encode_command(0x02, {0.9, 0.0, 200.0, 3.0, 0.0}, frames[1]);
  std::array<can::CanFrame, 16> inbox;
  const double silence_starts = sim.time();
  while (sim.time() < silence_starts + 0.25) {
    ASSERT_EQ(raw.send(frames).sent, 2u);
    ASSERT_EQ(serve_expected(sim, 2), 2u);
    sim.step();
    raw.wait_readable(20);
    while (raw.receive(inbox).received > 0) {
    }
  }
  EXPECT_FALSE(sim.motor(static_cast<std::size_t>(calf)).enabled());
  EXPECT_EQ(sim.motor(static_cast<std::size_t>(calf)).output_torque(), 0.0);
  EXPECT_EQ(sim.joint_torques()[calf], 0.0);
  EXPECT_TRUE(sim.motor(static_cast<std::size_t>(calf) - 1).enabled());

  // A command now is answered, but with status 0: a timed-out DaMiao needs a fresh enable.
  can::CanFrame poke;
  codec.encode_command(0x03, {-1.8, 0.0, 200.0, 3.0, 0.0}, poke);
  ASSERT_EQ(raw.send({&poke, 1}).sent, 1u);
  ASSERT_EQ(serve_expected(sim, 1), 1u);
  bool answered = false;
  for (int tries = 0; tries < 100 && !answered; ++tries) {
    raw.wait_readable(10);
    const auto r = raw.receive(inbox);
    for (std::size_t i = 0; i < r.received; ++i) {
      if (inbox[i].id != 0x13) continue;
      can::MitFeedback fb;
      ASSERT_EQ(codec.decode_feedback(inbox[i], fb), can::DecodeError::kNone);
      EXPECT_EQ(fb.status, can::MotorStatus::kDisabled);
      EXPECT_EQ(inbox[i].data[0] >> 4, 0);  // the status nibble on the wire
      answered = true;
    }
  }
  EXPECT_TRUE(answered);
  sim.step();
  EXPECT_FALSE(sim.motor(static_cast<std::size_t>(calf)).enabled());
}

TEST(SimClosedLoop, ScenarioEventsReachTheRobot) {
  SimConfig config = test::q12_on_udp();
  Simulation sim(config);
  Controller controller(config);
  ScenarioRunner scenario(parse_scenario(R"(
name: disturbances
duration: 2.5
events:
  - at: 0.8
    payload: {mass: 2.0}
  - at: 1.5
    push: {force: [0, 40, 0], duration: 0.2}
  - at: 1.0
    motor_error: {joint: RR_hip_joint, code: over-current}
  - at: 2.0
    frame_loss: {bus: RL, probability: 0.5}
  - at: 1.2
    motor_silent: {joint: FL_hip_joint}
  - at: 1.1
    motor_heat: {joint: RL_calf_joint, rotor_c: 90}
)",
                                         config, "inline"));
  enable_all(sim, controller);
  const auto& pose = config.robot.standing_pose.joints;
  const std::size_t rl = static_cast<std::size_t>(config.motors.find_bus("RL"));
  double max_vy = 0.0, force_before_payload = 0.0, force_after_payload = 0.0;
  std::uint64_t rl_frames_at_loss = 0;
  while (scenario.advance(sim, nullptr)) {
    const bool lossy = sim.time() >= 2.0 - 1e-9;  // the frame_loss event has fired
    if (lossy && rl_frames_at_loss == 0) rl_frames_at_loss = sim.bus_counters(rl).frames_in;
    if (!lossy) {
      const std::size_t silent = sim.time() >= 1.2 - 1e-9 ? 1 : 0;  // FL hip stops answering
      cycle(sim, controller, pose, 200.0, 3.0, silent);
      if (::testing::Test::HasFatalFailure()) return;
    } else {
      // With frame loss the controller cannot expect every reply.
      const std::size_t sent = controller.send_pd(pose, 200.0, 3.0);
      serve_expected(sim, sent);
      controller.poll();
      sim.step();
    }
    const GroundTruth g = sim.compute_ground_truth();
    if (std::abs(sim.time() - 0.75) < 1e-6) force_before_payload = vertical_foot_force(g);
    if (std::abs(sim.time() - 1.4) < 1e-6) force_after_payload = vertical_foot_force(g);
    max_vy = std::max(max_vy, g.linear_velocity.y());
  }
  EXPECT_NEAR(sim.time(), 2.5, 1e-6);
  // The feet carry the payload.
  EXPECT_NEAR(force_after_payload - force_before_payload, 2.0 * test::kGravity, 2.0);
  EXPECT_NEAR(sim.trunk_mass(), 5.2 + 2.0, 1e-9);
  // The push moved the trunk sideways, then the wrench was taken off again.
  EXPECT_GT(max_vy, 0.05);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(sim.data().xfrc_applied[6 * 1 + k], 0.0);
  // The injected error shows in the feedback and stops the motor's torque.
  EXPECT_EQ(controller.feedback("RR_hip_joint").joint.status, can::MotorStatus::kOverCurrent);
  EXPECT_EQ(sim.joint_torques()[config.motors.find_joint("RR_hip_joint")], 0.0);
  // The heated motor reports its rotor hot, cooling slowly (60 s time constant) from 90 C,
  // its driver as before (mos_c was left out), and keeps working: 90 C is below its limits.
  const can::MitFeedback& heated = controller.feedback("RL_calf_joint").joint;
  EXPECT_GE(heated.rotor_temperature_c, 85);
  EXPECT_LE(heated.rotor_temperature_c, 90);
  EXPECT_LT(heated.mos_temperature_c, 40);
  EXPECT_EQ(heated.status, can::MotorStatus::kEnabled);
  // The silent motor answered nothing after 1.2 s, so its last feedback is from then, and its
  // own CAN timeout (0.1 s) disabled it.
  const int fl_hip = config.motors.find_joint("FL_hip_joint");
  EXPECT_FALSE(sim.motor(static_cast<std::size_t>(fl_hip)).enabled());
  EXPECT_EQ(sim.motor(static_cast<std::size_t>(fl_hip)).commands_received(), 1200u);
  EXPECT_EQ(controller.feedback("FL_hip_joint").count, 1201u);  // the enable and 1200 commands
  // Half of RL's frames were lost after t = 2 s: 500 cycles x 3 commands, binomial(1500, 0.5)
  // is 750 +- 19 (1 sigma); the bound allows 6 sigma.
  const auto& rl_counters = sim.bus_counters(rl);
  const double received_after = static_cast<double>(rl_counters.frames_in - rl_frames_at_loss);
  EXPECT_NEAR(static_cast<double>(rl_counters.dropped_in), received_after / 2,
              6 * std::sqrt(received_after / 4));
}

TEST(SimClosedLoop, ServingAndSteppingDoNotAllocate) {
  // Without candump logs, the simulator's loop allocates nothing once running, so its timing
  // is not at the mercy of the heap.
  SimConfig config = test::q12_on_udp();
  Simulation sim(config);
  Controller controller(config);
  enable_all(sim, controller);
  const auto& pose = config.robot.standing_pose.joints;
  std::uint64_t allocations = 0;
  for (int k = 0; k < 200; ++k) {
    const std::size_t sent = controller.send_pd(pose, 200.0, 3.0);
    std::size_t served = 0;
    while (served < sent) {
      quadmpc::test::AllocationScope scope;
      served += sim.serve_buses();
      allocations += scope.allocations();
      if (served < sent) ::poll(nullptr, 0, 1);
    }
    {
      quadmpc::test::AllocationScope scope;
      sim.step();
      allocations += scope.allocations();
    }
    poll_expected(controller, sent);
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace quadmpc::sim
