// ProxDDP as the daemon's MPC (solver.method: proxddp) in lockstep against the MuJoCo robot on a
// slippery floor, beside Box-FDDP: neither may fall, ProxDDP's plans must keep their friction
// cones (the planned constraint violation) at least as well, and the feet must not slip more.
#include "lockstep.hpp"
#include "lockstep_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "quadmpc/daemon/safety_machine.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

// The floor's friction and the planner's (below it, as a robot's config would be).
constexpr double kFloorFriction = 0.25;
constexpr double kPlannedFriction = 0.2;

enum class Task { kTrot, kPush, kTurn };

Options slippery(const std::string& robot, const std::string& method, Task task) {
  static int instance = 0;
  Options o;
  o.config = test::source_path("config/" + robot + ".yaml");
  o.duration = 10.0;
  o.friction = kFloorFriction;
  o.udp_port_base = 45000 + static_cast<int>(::getpid() % 300) * 20 + 4 * (instance++ % 5);
  o.settings = {"solver.method=" + method,
                "solver.friction_coefficient=" + std::to_string(kPlannedFriction),
                "solver.constraints.cone_facets=8"};
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  o.events.push_back(task == Task::kTurn ? locomote(3.0, 0.0, 0.6) : locomote(3.0, 0.4, 0.0));
  if (task == Task::kPush) o.events.push_back(lateralPush(7.0, 40.0));
  return o;
}

struct Outcome {
  bool stood = false;  // in LOCOMOTE from 4 s to the end, no failed solve
  Summary summary;
};

Outcome runOne(const std::string& robot, const std::string& method, Task task) {
  const Result r = run(slippery(robot, method, task));
  Outcome out;
  out.summary = summarize(r);
  out.stood =
      window(r, 4.0, r.duration, SafetyState::Locomote).all_in_state && r.failed_solves == 0;
  std::printf("%s %s%s: %s, foot slip %.2f mm a stance, planned violation median %.3g max %.3g\n",
              robot.c_str(), method.c_str(),
              task == Task::kPush ? " + 40 N push" : (task == Task::kTurn ? " turning" : ""),
              out.stood ? "stood" : "FELL", out.summary.foot_slip_mm,
              out.summary.plan_violation_median, out.summary.plan_violation_max);
  if (!out.stood) std::printf("%s", transitions(r).c_str());
  return out;
}

void compare(const std::string& robot, Task task) {
  const Outcome box = runOne(robot, "box-fddp", task);
  const Outcome prox = runOne(robot, "proxddp", task);
  EXPECT_TRUE(box.stood);
  EXPECT_TRUE(prox.stood);
  // The bound stated for ProxDDP's 1-iteration plans: the median plan within 0.5 (N of a cone,
  // N·m of a torque limit) of its constraints (q12: 0, lynx: 0.29 measured), and never further
  // out than Box-FDDP's median plan.
  EXPECT_LE(prox.summary.plan_violation_median, 0.5);
  EXPECT_LE(prox.summary.plan_violation_median, box.summary.plan_violation_median + 1e-9);
  // Not more slip (within 2 %: the feet's travel a stance is mostly their roll, the same for
  // both methods at this friction).
  EXPECT_LE(prox.summary.foot_slip_mm, 1.02 * box.summary.foot_slip_mm);
}

TEST(ProxDdpClosedLoop, Q12TrotsOnASlipperyFloor) {
  compare("q12", Task::kTrot);
}
TEST(ProxDdpClosedLoop, Q12TakesA40NewtonPushOnASlipperyFloor) {
  compare("q12", Task::kPush);
}
TEST(ProxDdpClosedLoop, Q12TurnsOnASlipperyFloor) {
  compare("q12", Task::kTurn);
}
TEST(ProxDdpClosedLoop, LynxTrotsOnASlipperyFloor) {
  compare("lynx", Task::kTrot);
}

}  // namespace
}  // namespace quadmpc::lockstep
