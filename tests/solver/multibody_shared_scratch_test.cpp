// A shooting problem lends its knots one work space per thread (the rigid-body dynamics::Data,
// the Euler step's full-size Jacobians) instead of one per knot. Nothing may leak from one knot
// to the next through it: on the walking benchmark, at random states, every knot's values and
// derivatives after the problem's passes (1 and 2 threads) must equal, bit for bit, those of data
// of its own evaluated alone.
#include <gtest/gtest.h>

#include <limits>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/integrated_euler.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/multibody/impulse.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"

namespace quadmpc::solver::test {
namespace {

// The contact forces a knot keeps (contact or impulse knot).
const dynamics::ContactVector& knotForces(const ActionDataAbstract& data) {
  if (const auto* euler = dynamic_cast<const IntegratedActionDataEuler*>(&data)) {
    return static_cast<const DifferentialActionDataContactFwdDynamics&>(*euler->differential)
        .multibody.lambda;
  }
  return dynamic_cast<const ActionDataImpulse&>(data).multibody.lambda;
}

void expectSameKnot(const ActionDataAbstract& shared, const ActionDataAbstract& alone, int k) {
  EXPECT_EQ(shared.cost, alone.cost) << "knot " << k;
  EXPECT_TRUE(shared.xnext == alone.xnext) << "knot " << k;
  EXPECT_TRUE(shared.Fx == alone.Fx) << "knot " << k;
  EXPECT_TRUE(shared.Fu == alone.Fu) << "knot " << k;
  EXPECT_TRUE(shared.Lx == alone.Lx) << "knot " << k;
  EXPECT_TRUE(shared.Lu == alone.Lu) << "knot " << k;
  EXPECT_TRUE(shared.Lxx == alone.Lxx) << "knot " << k;
  EXPECT_TRUE(shared.Luu == alone.Luu) << "knot " << k;
  EXPECT_TRUE(shared.Lxu == alone.Lxu) << "knot " << k;
  EXPECT_TRUE(knotForces(shared) == knotForces(alone)) << "knot " << k;
}

TEST(SolverSharedScratch, KnotsSeeNothingOfOtherKnotsThroughTheThreadsWorkSpace) {
  WalkingBenchmarkOptions options;
  options.feet = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  const auto walk = buildWalkingBenchmark(q12Model(), q12StandingState(*q12Model()), options);
  auto& problem = *walk.problem;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> torque(-5.0, 5.0);
  std::vector<Eigen::VectorXd> xs = walk.xs, us = walk.us;
  for (auto& x : xs) x = randomState(*q12Model(), rng, 0.5);
  for (auto& u : us) {
    for (int i = 0; i < u.size(); ++i) u[i] += torque(rng);
  }
  // The problem's knots keep no work space of their own.
  for (int k = 0; k < problem.T(); ++k) {
    EXPECT_EQ(problem.runningData(k).owned_scratch, nullptr) << "knot " << k;
  }
  for (int threads : {1, 2}) {
    problem.setThreads(threads);
    // Two passes in different orders of knots per thread: calc, then fused, then calcDiff.
    problem.calc(xs, us);
    problem.calcAndDiff(xs, us);
    problem.calc(xs, us);
    problem.calcDiff(xs, us);
    for (int k = 0; k < problem.T(); ++k) {
      const auto i = static_cast<std::size_t>(k);
      const ActionModelAbstract& model = problem.runningModel(k);
      auto alone = model.createData();
      ASSERT_NE(alone->owned_scratch, nullptr);
      model.calc(*alone, xs[i], us[i]);
      model.calcDiff(*alone, xs[i], us[i]);
      expectSameKnot(problem.runningData(k), *alone, k);
    }
  }
}

// A trajectory that diverged to Inf (the line search rejects it, but its knots were evaluated)
// leaves nothing in the threads' work space: the next evaluation of a sane trajectory equals
// that of knots with work spaces of their own, every knot bit for bit.
TEST(SolverSharedScratch, ADivergedTrajectoryLeavesNoNonFiniteNumbersBehind) {
  WalkingBenchmarkOptions options;
  options.feet = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  const auto walk = buildWalkingBenchmark(q12Model(), q12StandingState(*q12Model()), options);
  auto& problem = *walk.problem;
  std::vector<Eigen::VectorXd> diverged = walk.xs;
  for (std::size_t k = 20; k < diverged.size(); ++k) {
    diverged[k][8] = std::numeric_limits<double>::infinity();  // a joint angle
  }
  for (int threads : {1, 2}) {
    problem.setThreads(threads);
    problem.calc(diverged, walk.us);
    problem.calcDiff(diverged, walk.us);
    EXPECT_FALSE(problem.runningData(30).Lx.allFinite());
    problem.calc(walk.xs, walk.us);
    problem.calcDiff(walk.xs, walk.us);
    for (int k = 0; k < problem.T(); ++k) {
      const auto i = static_cast<std::size_t>(k);
      const ActionModelAbstract& model = problem.runningModel(k);
      auto alone = model.createData();
      model.calc(*alone, walk.xs[i], walk.us[i]);
      model.calcDiff(*alone, walk.xs[i], walk.us[i]);
      expectSameKnot(problem.runningData(k), *alone, k);
    }
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
