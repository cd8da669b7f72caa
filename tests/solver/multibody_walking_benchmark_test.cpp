// The structure of Crocoddyl's walking benchmark (what quadmpc-bench crocoddyl-walk times): knot
// count and types, FDDP makes progress from the standing guess, threads do not change results.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "multibody_test_support.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"
#include "quadmpc/solver/solver_fddp.hpp"

namespace quadmpc::solver::test {
namespace {

TEST(SolverMultibodyWalkingBenchmark, HasCrocoddylsKnotStructure) {
  const WalkingBenchmark walk = q12Walk();
  // 2 + (25 + 1) + (25 + 1) + 2 + (25 + 1) + (25 + 1) = 108 knots, the last one terminal.
  EXPECT_EQ(walk.problem->T() + 1, 108);
  int impulses = 0;
  for (int k = 0; k < walk.problem->T(); ++k) {
    if (walk.problem->runningModel(k).nu() == 0) ++impulses;
  }
  EXPECT_EQ(impulses, 3);                             // the fourth touchdown is the terminal knot
  EXPECT_EQ(walk.problem->runningModel(27).nu(), 0);  // after 2 support + 25 swing knots
  EXPECT_EQ(walk.problem->terminalModel().nu(), 0);
  ASSERT_EQ(static_cast<int>(walk.us.size()), walk.problem->T());
  EXPECT_EQ(walk.us[0].size(), 12);
  EXPECT_EQ(walk.us[27].size(), 0);
}

TEST(SolverMultibodyWalkingBenchmark, FddpMakesProgressAndThreadsAgree) {
  const WalkingBenchmark walk = q12Walk();
  SolverFDDP one(walk.problem);
  walk.problem->setThreads(1);
  one.solve(walk.xs, walk.us, 1);
  const double first_cost = one.cost();
  one.solve(walk.xs, walk.us, 4);
  EXPECT_TRUE(std::isfinite(one.cost()));
  EXPECT_LT(one.cost(), first_cost);
  const auto xs1 = one.xs();
  SolverFDDP two(walk.problem);
  walk.problem->setThreads(2);
  two.solve(walk.xs, walk.us, 4);
  for (std::size_t k = 0; k < xs1.size(); ++k) {
    EXPECT_LT((two.xs()[k] - xs1[k]).lpNorm<Eigen::Infinity>(), 1e-12) << "knot " << k;
  }
}

TEST(SolverMultibodyWalkingBenchmark, SolvesWithImpulseKnotsDoNotAllocate) {
  const WalkingBenchmark walk = q12Walk();
  SolverFDDP solver(walk.problem);
  solver.solve(walk.xs, walk.us, 1);
  quadmpc::test::AllocationScope scope;
  solver.solve(walk.xs, walk.us, 2);
  solver.solveInPlace(1);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace quadmpc::solver::test
