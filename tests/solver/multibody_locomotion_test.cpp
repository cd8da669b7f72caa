// The locomotion problem builder: a trot over the horizon converges from a standing guess and
// the feet follow the schedule (swing feet lift toward their footholds, stance feet stay).
#include <gtest/gtest.h>

#include <cstdio>

#include "alloc_counter.hpp"
#include "multibody_test_support.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/solver_fddp.hpp"

namespace quadmpc::solver::test {
namespace {

std::vector<Eigen::Vector3d> feetAt(const dynamics::Model& model, const Eigen::VectorXd& x,
                                    const LocomotionProblem& loco) {
  dynamics::Data pin(model);
  dynamics::forwardKinematics(model, pin, x.head(19));
  std::vector<Eigen::Vector3d> p;
  for (int f = 0; f < 4; ++f)
    p.push_back(dynamics::updateFramePlacement(model, pin, loco.footFrame(f)).p);
  return p;
}

TEST(SolverMultibodyLocomotion, TrotConvergesAndFeetFollowTheSchedule) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  const auto schedule = trotSchedule();
  LocomotionProblem loco(model, x0, q12Settings(static_cast<int>(schedule.size())));
  LocomotionCommand cmd;
  cmd.vx = 0.2;
  cmd.body_height = 0.2848;
  cmd.step_height = 0.05;
  loco.update(x0, schedule, cmd);
  std::vector<Eigen::VectorXd> xs, us;
  loco.standingGuess(x0, xs, us);
  SolverFDDP solver(loco.problem());
  solver.th_stop = 1e-5;
  // 25: the swing's minimum-jerk horizontal travel (lift first, then across) took this cold
  // start from 20 iterations to 22.
  const bool converged = solver.solve(xs, us, 25);
  EXPECT_TRUE(converged) << "iterations " << solver.iterations() << " stop " << solver.stop();
  EXPECT_LE(solver.iterations(), 25);
  std::printf("trot: %d FDDP iterations, stop %.3g, cost %.6g\n", solver.iterations(),
              solver.stop(), solver.cost());
  EXPECT_LT(solver.gapNorm(), 1e-8);

  const auto start = feetAt(*model, x0, loco);
  const double ground = start[0].z();
  for (int k = 0; k < static_cast<int>(schedule.size()); ++k) {
    const auto feet = feetAt(*model, solver.xs()[k + 1], loco);
    for (int f = 0; f < 4; ++f) {
      const bool stance_now = (schedule[k] >> f) & 1U;
      const bool stance_next =
          k + 1 < static_cast<int>(schedule.size()) && ((schedule[k + 1] >> f) & 1U);
      if (stance_now && stance_next) {
        // Held by the contact: on the ground and not sliding.
        EXPECT_NEAR(feet[f].z(), ground, 5e-3) << "knot " << k << " foot " << f;
      }
    }
  }
  // Mid-swing (6 knots into the 12-knot swings) the swing feet are well off the ground and the
  // stance feet are not.
  const auto mid1 = feetAt(*model, solver.xs()[4 + 6], loco);
  EXPECT_GT(mid1[1].z() - ground, 0.02);  // RF swings
  EXPECT_GT(mid1[2].z() - ground, 0.02);  // LH swings
  EXPECT_LT(std::abs(mid1[0].z() - ground), 5e-3);
  const auto mid2 = feetAt(*model, solver.xs()[20 + 6], loco);
  EXPECT_GT(mid2[0].z() - ground, 0.02);  // LF swings
  EXPECT_GT(mid2[3].z() - ground, 0.02);  // RH swings
  // The robot walks forward: the swung feet land ahead of where they started.
  const auto end = feetAt(*model, solver.xs().back(), loco);
  for (int f = 0; f < 4; ++f) EXPECT_GT(end[f].x() - start[f].x(), 0.02) << "foot " << f;
  EXPECT_GT(solver.xs().back()[0] - x0[0], 0.03);
}

TEST(SolverMultibodyLocomotion, UpdateAndBoxSolveDoNotAllocate) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  const auto schedule = trotSchedule();
  LocomotionProblem loco(model, x0, q12Settings(static_cast<int>(schedule.size())));
  LocomotionCommand cmd;
  cmd.vx = 0.1;
  loco.update(x0, schedule, cmd);
  std::vector<Eigen::VectorXd> xs, us;
  loco.standingGuess(x0, xs, us);
  SolverBoxFDDP solver(loco.problem());
  solver.solve(xs, us, 2);
  std::vector<StanceMask> shifted(schedule.begin() + 2, schedule.end());
  shifted.push_back(kAll);
  shifted.push_back(kAll);
  quadmpc::test::AllocationScope scope;
  cmd.yaw_rate = 0.3;
  loco.update(solver.xs()[1], shifted, cmd);
  solver.solveInPlace(2);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_THROW(loco.update(x0, std::span<const StanceMask>(shifted).first(3), cmd),
               std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::solver::test

namespace quadmpc::solver::test {
namespace {

// Without a body height in the command the base is held at the nominal state's height above
// its feet's ground (not at a built-in number): the same reference as an explicit command of it.
TEST(SolverMultibodyLocomotion, TheDefaultBodyHeightIsTheNominalStatesHeight) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  LocomotionSettings settings = q12Settings(10);
  settings.foot_radius = 0.02;
  const std::vector<StanceMask> stand(10, kAll);
  LocomotionProblem loco(model, x0, settings);
  const auto feet = feetAt(*model, x0, loco);
  double ground = 0.0;
  for (const auto& p : feet) ground += (p.z() - settings.foot_radius) / 4.0;
  EXPECT_NEAR(loco.nominalBodyHeight(), x0[2] - ground, 1e-12);
  // Lower the whole state: the default keeps the nominal height above the new ground.
  Eigen::VectorXd x_low = x0;
  x_low[2] -= 0.1;
  LocomotionProblem lowered(model, x_low, settings);
  EXPECT_NEAR(lowered.nominalBodyHeight(), loco.nominalBodyHeight(), 1e-12);

  LocomotionCommand implicit, explicit_height;
  explicit_height.body_height = loco.nominalBodyHeight();
  explicit_height.step_height = 0.2 * loco.nominalBodyHeight();
  loco.update(x0, stand, implicit);
  std::vector<Eigen::VectorXd> xs, us;
  loco.standingGuess(x0, xs, us);
  const double cost_implicit = loco.problem()->calc(xs, us);
  loco.update(x0, stand, explicit_height);
  EXPECT_DOUBLE_EQ(loco.problem()->calc(xs, us), cost_implicit);
  explicit_height.body_height += 0.05;
  loco.update(x0, stand, explicit_height);
  EXPECT_GT(loco.problem()->calc(xs, us), cost_implicit);
}

// Blind terrain: the problem remembers where each foot last stood, fits the plane through
// those four points, and lands each swing at its foot's last height, lowered (never raised) by
// the plane's fall from there. The robot is tilted nose up, then nose down, so that its four
// feet lie on a known inclined plane.
TEST(SolverMultibodyLocomotion, FootholdsFollowTheGroundPlaneThroughTheFeetDownhillOnly) {
  auto model = q12Model();
  const Eigen::VectorXd x_stand = q12StandingState(*model);
  for (const double pitch : {-0.15, 0.15}) {  // about y: negative lifts the front feet
    LocomotionProblem loco(model, x_stand, q12Settings(40));
    Eigen::VectorXd x = x_stand;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()));
    x.segment<4>(3) = q.coeffs();
    const auto feet = feetAt(*model, x, loco);
    LocomotionCommand cmd;
    cmd.vx = 0.3;
    cmd.step_height = 0.05;
    const std::vector<StanceMask> standing(40, kAll);
    loco.update(x, standing, cmd);
    // The plane through the four (coplanar) feet: z = a + b·x + c·y with b = −tan(pitch) for a
    // rotation of the whole robot about y through the base origin.
    const Eigen::Vector3d& plane = loco.groundPlane();
    for (const auto& p : feet)
      EXPECT_NEAR(plane[0] + plane[1] * p.x() + plane[2] * p.y(), p.z(), 1e-9);
    EXPECT_NEAR(plane[1], -std::tan(pitch), 1e-9);
    EXPECT_NEAR(plane[2], 0.0, 1e-9);
    // The front-left foot now swings for knots [0, 20) and lands ahead of where it stood.
    std::vector<StanceMask> swing(40, kAll);
    for (int k = 0; k < 20; ++k) swing[k] = kAll & ~StanceMask{1};
    loco.update(x, swing, cmd);
    const Eigen::Vector3d target = loco.swingTarget(19, 0);
    ASSERT_GT(target.x(), feet[0].x() + 0.02);  // ahead
    const double fall =
        plane[1] * (target.x() - feet[0].x()) + plane[2] * (target.y() - feet[0].y());
    const double expected = feet[0].z() + std::min(0.0, fall);
    EXPECT_NEAR(target.z(), expected, 1e-9) << "pitch " << pitch;
    if (pitch < 0.0) {
      EXPECT_NEAR(target.z(), feet[0].z(), 1e-9);  // uphill: its own height
    } else {
      EXPECT_LT(target.z(), feet[0].z() - 0.005);  // downhill: lowered
    }
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
