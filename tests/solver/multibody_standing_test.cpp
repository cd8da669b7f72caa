// A quadruped standing on four feet: FDDP finds the static pose whose contact forces carry the
// robot's weight; 1 and 2 OpenMP threads give identical solutions; solves do not allocate.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "multibody_test_support.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/integrated_euler.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/shooting_problem.hpp"
#include "quadmpc/solver/solver_fddp.hpp"

namespace quadmpc::solver::test {
namespace {

using Knot = DifferentialActionModelContactFwdDynamics;
using KnotData = DifferentialActionDataContactFwdDynamics;

struct Standing {
  std::shared_ptr<const dynamics::Model> model;
  std::shared_ptr<StateMultibody> state;
  std::shared_ptr<Knot> running;
  std::shared_ptr<ShootingProblem> problem;
  Eigen::VectorXd x_stand;
  Eigen::VectorXd u_static;
};

Standing makeStanding(int knots) {
  Standing s;
  s.model = q12Model();
  s.state = std::make_shared<StateMultibody>(s.model);
  s.x_stand = q12StandingState(*s.model);
  dynamics::Data pin(*s.model);
  dynamics::forwardKinematics(*s.model, pin, s.x_stand.head(19));
  dynamics::ContactSet feet;
  feet.frame = dynamics::ReferenceFrame::LocalWorldAligned;
  feet.kd = 50.0;
  for (const char* name : kQ12Feet) {
    const int id = s.model->frameId(name);
    feet.add(id, dynamics::updateFramePlacement(*s.model, pin, id).p);
  }
  Eigen::VectorXd w(36);
  w << Eigen::VectorXd::Constant(3, 10.0), Eigen::VectorXd::Constant(3, 100.0),
      Eigen::VectorXd::Constant(12, 1.0), Eigen::VectorXd::Constant(18, 1.0);
  auto make_costs = [&](bool with_control) {
    auto costs = std::make_shared<CostSum>(s.state, 12);
    costs->addTerm(
        "state",
        std::make_shared<CostModelResidual>(std::make_shared<ResidualState>(s.state, s.x_stand, 12),
                                            std::make_shared<ActivationWeightedQuad>(w)),
        10.0);
    if (with_control) {
      costs->addTerm("control",
                     std::make_shared<CostModelResidual>(
                         std::make_shared<ResidualControl>(s.state, Eigen::VectorXd::Zero(12))),
                     1e-3);
    }
    return costs;
  };
  s.running = std::make_shared<Knot>(s.state, make_costs(true), feet);
  s.u_static = s.running->quasiStatic(s.x_stand);
  // Regularize toward the torques that hold the pose, so the optimum is exactly static.
  static_cast<ResidualControl&>(s.running->costs().term(1).cost->residual())
      .setReference(s.u_static);
  auto terminal_knot = std::make_shared<Knot>(s.state, make_costs(false), feet);
  auto running = std::make_shared<IntegratedActionModelEuler>(s.running, 0.01);
  auto terminal = std::make_shared<IntegratedActionModelEuler>(terminal_knot, 0.0);
  s.problem = std::make_shared<ShootingProblem>(
      s.x_stand, std::vector<ShootingProblem::ModelPtr>(knots, running), terminal);
  return s;
}

const KnotData& knotData(const ShootingProblem& problem, int k) {
  const auto& d = static_cast<const IntegratedActionDataEuler&>(problem.runningData(k));
  return static_cast<const KnotData&>(*d.differential);
}

TEST(SolverMultibodyStanding, QuasiStaticTorquesHoldThePose) {
  Standing s = makeStanding(2);
  auto data = s.running->createData();
  s.running->calc(*data, s.x_stand, s.u_static);
  EXPECT_LT(data->xout.lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(SolverMultibodyStanding, FddpConvergesToAStaticPoseCarryingTheWeight) {
  Standing s = makeStanding(25);
  SolverFDDP solver(s.problem);
  // Infeasible guess: a lower base and bent knees at every knot, zero torques.
  Eigen::VectorXd guess = s.x_stand;
  guess[2] -= 0.03;
  for (int leg = 0; leg < 4; ++leg) guess[7 + 3 * leg + 2] += 0.1;
  std::vector<Eigen::VectorXd> xs(26, guess);
  std::vector<Eigen::VectorXd> us(25, Eigen::VectorXd::Zero(12));
  const bool converged = solver.solve(xs, us, 100);
  EXPECT_TRUE(converged) << "iterations " << solver.iterations() << " stop " << solver.stop();
  EXPECT_LT(solver.gapNorm(), 1e-9);
  const double weight = dynamics::totalMass(*s.model) * 9.81;
  EXPECT_NEAR(weight, 12.7 * 9.81, 0.05 * weight);  // the robot's description: 12.7 kg
  for (int k = 0; k < 25; ++k) {
    const auto& lambda = knotData(*s.problem, k).multibody.lambda;
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (int c = 0; c < 4; ++c) total += lambda.segment<3>(3 * c);
    EXPECT_NEAR(total.z(), weight, 1e-3 * weight) << "knot " << k;
    EXPECT_NEAR(total.x(), 0.0, 1e-3 * weight) << "knot " << k;
    EXPECT_NEAR(total.y(), 0.0, 1e-3 * weight) << "knot " << k;
    EXPECT_LT(solver.xs()[k].tail(18).lpNorm<Eigen::Infinity>(), 1e-6) << "knot " << k;
    for (int c = 0; c < 4; ++c) EXPECT_GT(lambda[3 * c + 2], 0.0);  // pushing on the ground
  }
}

TEST(SolverMultibodyStanding, TwoThreadsGiveTheSingleThreadSolution) {
  Standing s = makeStanding(20);
  Eigen::VectorXd x0 = s.x_stand;
  x0[2] -= 0.02;
  x0[19 + 6] = 0.5;  // a joint velocity kick: the problem is not static
  s.problem->setX0(x0);
  std::vector<Eigen::VectorXd> xs(21, s.x_stand);
  std::vector<Eigen::VectorXd> us(20, s.u_static);
  SolverFDDP one(s.problem);
  s.problem->setThreads(1);
  one.solve(xs, us, 5);
  const auto xs1 = one.xs();
  const auto us1 = one.us();
  const auto K1 = one.K();
  SolverFDDP two(s.problem);
  s.problem->setThreads(2);
  two.solve(xs, us, 5);
  for (int k = 0; k < 20; ++k) {
    EXPECT_LT((two.us()[k] - us1[k]).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LT((two.xs()[k + 1] - xs1[k + 1]).lpNorm<Eigen::Infinity>(), 1e-12);
    EXPECT_LT((two.K()[k] - K1[k]).lpNorm<Eigen::Infinity>(), 1e-12);
  }
  EXPECT_EQ(one.iterations(), two.iterations());
}

TEST(SolverMultibodyStanding, SolvesAndContactChangesDoNotAllocate) {
  for (int threads : {1, 2}) {
    Standing s = makeStanding(20);
    s.problem->setThreads(threads);
    SolverFDDP solver(s.problem);
    std::vector<Eigen::VectorXd> xs(21, s.x_stand);
    std::vector<Eigen::VectorXd> us(20, s.u_static);
    solver.solve(xs, us, 2);  // warm-up (OpenMP pool)
    quadmpc::test::AllocationScope scope;
    for (int repeat = 0; repeat < 3; ++repeat) {
      // Lift a foot and put it back: knot parameters change in place.
      s.running->contacts().count = 3;
      s.running->costs().setWeight("control", 1e-2);
      solver.solve(xs, us, 2);
      s.running->contacts().count = 4;
      s.running->costs().setWeight("control", 1e-3);
      solver.solveInPlace(1);
    }
    EXPECT_EQ(scope.allocations(), 0u) << "threads " << threads;
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
