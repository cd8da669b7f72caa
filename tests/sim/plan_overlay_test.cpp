// The controller's plan in the simulator's pictures: ControllerStatusListener turns the daemon's
// rt/quadmpc/plan into the trunk's path and the footholds (over real Cyclone DDS, in this
// process), and RobotScene draws one segment per step of the path and a sphere per foothold.
#include <gtest/gtest.h>

#include <quadmpc/dds/participant.hpp>
#include <quadmpc/dds/telemetry_writers.hpp>

#include <chrono>
#include <thread>

#include "quadmpc/sim/robot_scene.hpp"
#include "quadmpc/sim/sim_dds.hpp"
#include "quadmpc/sim/simulation.hpp"
#include "sim_test_support.hpp"

namespace quadmpc::sim {
namespace {

TEST(PlanOverlay, TheListenerTurnsThePlanIntoAPathAndTouchdowns) {
  const dds::Participant participant(static_cast<dds_domainid_t>(180 + ::getpid() % 20));
  ControllerStatusListener listener(participant);
  dds::PlanWriter writer(participant, "odom");
  // Three knots: all four feet down, then FL and RR lift, then they touch down again.
  std::vector<dds::PlanKnot> knots(3);
  for (int k = 0; k < 3; ++k) {
    knots[k].base_position = {0.1 * k, 0.0, 0.28};
    for (int f = 0; f < 4; ++f) knots[k].feet[f] = {0.1 * k + f, 0.0, 0.0};
  }
  knots[0].contact_mask = 0b1111;
  knots[1].contact_mask = 0b0110;
  knots[2].contact_mask = 0b1111;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  const ControllerReport* report = nullptr;
  while (std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(writer.publish(0, 1, 0.02, knots).ok());
    report = &listener.poll();
    if (!report->plan_base.empty()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_NE(report, nullptr);
  ASSERT_EQ(report->plan_base.size(), 3u) << "no plan heard";
  EXPECT_DOUBLE_EQ(report->plan_base[2].x(), 0.2);
  // Four at knot 0, then FL (foot 0) and RR (foot 3) touching down again at knot 2.
  ASSERT_EQ(report->plan_footholds.size(), 6u);
  EXPECT_DOUBLE_EQ(report->plan_footholds[4].x(), 0.2 + 0);
  EXPECT_DOUBLE_EQ(report->plan_footholds[5].x(), 0.2 + 3);
}

TEST(PlanOverlay, TheSceneDrawsASegmentPerStepAndASpherePerFoothold) {
  const SimConfig config = test::q12_on_udp();
  Simulation sim(config);
  RobotScene scene(sim.model(), config.robot.feet);
  SceneState state;
  state.qpos.assign(sim.model().qpos0, sim.model().qpos0 + sim.model().nq);
  scene.pose(state);
  const CameraAim aim;
  const int without = scene.update(free_camera(aim), &state).ngeom;
  state.plan_base = {{0.0, 0.0, 0.28}, {0.05, 0.0, 0.28}, {0.1, 0.0, 0.28}};
  state.plan_footholds = {{0.2, 0.1, 0.0}, {0.2, -0.1, 0.0}};
  const mjvScene& drawn = scene.update(free_camera(aim), &state);
  EXPECT_EQ(drawn.ngeom, without + 2 + 2);
  const mjvGeom& last = drawn.geoms[drawn.ngeom - 1];
  EXPECT_EQ(last.type, mjGEOM_SPHERE);
  EXPECT_FLOAT_EQ(last.pos[1], -0.1f);
}

}  // namespace
}  // namespace quadmpc::sim
