// solve() and the warm start do not touch the heap after set-up.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/warm_start.hpp"
#include "solver_test_models.hpp"

namespace quadmpc::solver::test {
namespace {

using quadmpc::test::AllocationScope;

template <typename Solver>
void expectAllocationFreeSolves(std::shared_ptr<ShootingProblem> problem, int threads,
                                ParallelRiccati riccati = ParallelRiccati::kOff) {
  problem->setThreads(threads);
  Solver solver(problem);
  solver.parallel_riccati = riccati;
  std::mt19937 rng(21);
  std::vector<Eigen::VectorXd> xs(static_cast<std::size_t>(problem->T() + 1), problem->x0());
  std::vector<Eigen::VectorXd> us;
  for (int k = 0; k < problem->T(); ++k) {
    us.push_back(randomVector(rng, problem->runningModel(k).nu(), 0.5));
  }
  solver.solve(xs, us, 3);  // warm-up: OpenMP starts its thread pool here
  AllocationScope scope;
  for (int repeat = 0; repeat < 5; ++repeat) {
    solver.solve(xs, us, 20);  // copies the guess into preallocated storage
    solver.solveInPlace(1);    // fixed-iteration MPC mode
    problem->calcAndDiff(solver.xs(), solver.us());
  }
  EXPECT_EQ(scope.allocations(), 0u) << "threads=" << threads;
  EXPECT_GT(solver.iterations(), 0);
}

std::shared_ptr<ShootingProblem> boundedUnicycle() {
  auto problem = unicycleProblem();
  auto model = std::make_shared<UnicycleModel>(0.1, 1.0, 1.0);
  model->setControlBounds(Eigen::Vector2d(-0.4, -0.6), Eigen::Vector2d(0.4, 0.6));
  for (int k = 0; k < problem->T(); ++k) problem->setRunningModel(k, model);
  return problem;
}

TEST(SolverAllocation, FddpOnAnLqProblem) {
  std::mt19937 rng(2);
  for (int threads : {1, 2}) {
    expectAllocationFreeSolves<SolverFDDP>(randomLQProblem(rng, 6, 3, 30), threads);
  }
}

TEST(SolverAllocation, DdpAndFddpOnCostedEulerModels) {
  for (int threads : {1, 2}) {
    expectAllocationFreeSolves<SolverDDP>(cartProblem(0.5), threads);
    expectAllocationFreeSolves<SolverFDDP>(cartProblem(0.5, 20, 0.05, 9.81), threads);
  }
}

TEST(SolverAllocation, BoxFddpWithBounds) {
  for (int threads : {1, 2}) expectAllocationFreeSolves<SolverBoxFDDP>(boundedUnicycle(), threads);
}

TEST(SolverAllocation, TheParallelBackwardPassAndItsAutoMeasurement) {
  // kAuto measures during the solves below (16 passes), then keeps one: neither allocates.
  std::mt19937 rng(4);
  for (const ParallelRiccati mode : {ParallelRiccati::kOn, ParallelRiccati::kAuto}) {
    expectAllocationFreeSolves<SolverFDDP>(randomLQProblem(rng, 20, 6, 40), 2, mode);
    expectAllocationFreeSolves<SolverBoxFDDP>(boundedUnicycle(), 2, mode);
  }
}

TEST(SolverAllocation, WarmStartShiftAndCostUpdates) {
  auto problem = unicycleProblem(20);
  SolverFDDP solver(problem);
  solver.solve({}, {}, 50);
  TimedSolution stamped(20, 3, 3, 2), shifted(20, 3, 3, 2);
  stamped.dts.assign(20, 0.1);
  shifted.dts.assign(20, 0.1);
  SolutionShifter shifter(std::make_shared<StateVector>(3));

  auto cart = cartProblem(0.0);
  auto& euler = static_cast<const IntegratedActionModelEuler&>(cart->runningModel(0));
  auto& dam = static_cast<const DifferentialActionModelCosted&>(euler.differential());
  CostSum& costs = dam.costs();
  const int u_term = costs.termIndex("u");
  auto& residual = static_cast<ResidualControl&>(costs.term(u_term).cost->residual());
  const Eigen::VectorXd uref = Eigen::VectorXd::Constant(1, 0.3);

  AllocationScope scope;
  for (int repeat = 0; repeat < 5; ++repeat) {
    stamped.assign(solver, 0.1 * repeat);
    shifter.shift(stamped, 0.1 * repeat + 0.037, shifted, problem.get());
    loadGuess(shifted, solver);
    problem->setX0(shifted.xs[0]);
    solver.solveInPlace(2);
    costs.term(u_term).weight = 0.5 + repeat;
    costs.term(u_term).active = repeat % 2 == 0;
    residual.setReference(uref);
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace quadmpc::solver::test
