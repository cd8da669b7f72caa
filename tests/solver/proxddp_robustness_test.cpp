// SolverProxDDP's real-time properties: no allocation in solve (1 and 2 threads, warm start with
// shifted multipliers), the 2-thread result equal to the 1-thread one, and a NaN in a constraint
// never turning into a policy.
#include <gtest/gtest.h>

#include <limits>

#include "alloc_counter.hpp"
#include "constrained_lq.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"

namespace quadmpc::solver::test {
namespace {

using quadmpc::test::AllocationScope;

TEST(ProxDdpRobustness, SolvesWithoutAllocating) {
  for (int threads : {1, 2}) {
    std::mt19937 rng(11);
    ConstrainedLQ p = makeConstrainedLQ(rng, 6, 3, 30, 3, 2, ConstraintSet::Kind::kNegativeOrthant);
    p.problem->setThreads(threads);
    SolverProxDDP solver(p.problem);
    solver.update_multipliers_at_exit = true;
    Eigen::VectorXd y(64);
    solver.solve({}, {}, 3);  // warm-up: OpenMP starts its thread pool here
    AllocationScope scope;
    for (int repeat = 0; repeat < 5; ++repeat) {
      solver.solve({}, {}, 30);
      solver.shiftMultipliers(1);
      solver.solveInPlace(1);  // the MPC's fixed budget
      solver.resetMultipliers();
      solver.setMu(1e-3);
    }
    EXPECT_EQ(scope.allocations(), 0u) << "threads=" << threads;
    EXPECT_GT(solver.iterations(), 0);
    EXPECT_FALSE(solver.log().empty());
  }
}

TEST(ProxDdpRobustness, TwoThreadsGiveTheOneThreadResult) {
  std::mt19937 rng_a(12), rng_b(12);
  ConstrainedLQ a = makeConstrainedLQ(rng_a, 6, 3, 40, 3, 2, ConstraintSet::Kind::kNegativeOrthant);
  ConstrainedLQ b = makeConstrainedLQ(rng_b, 6, 3, 40, 3, 2, ConstraintSet::Kind::kNegativeOrthant);
  b.problem->setThreads(2);
  SolverProxDDP serial(a.problem), parallel(b.problem);
  serial.solve({}, {}, 25);
  parallel.solve({}, {}, 25);
  ASSERT_EQ(serial.iterations(), parallel.iterations());
  EXPECT_EQ(serial.mu(), parallel.mu());
  EXPECT_EQ(serial.primalInfeasibility(), parallel.primalInfeasibility());
  Eigen::VectorXd ya, yb;
  for (int k = 0; k <= a.T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    EXPECT_EQ(serial.xs()[K], parallel.xs()[K]) << k;
    if (k < a.T) {
      EXPECT_EQ(serial.K()[K], parallel.K()[K]) << k;
    }
    serial.multipliers(k, ya);
    parallel.multipliers(k, yb);
    EXPECT_EQ(ya, yb) << k;
  }
}

// r = x₀ (the first state coordinate) − 10, except NaN from the `poison_after`-th evaluation on.
class PoisonedResidual final : public ResidualModelAbstract {
 public:
  PoisonedResidual(std::shared_ptr<const StateAbstract> state, int nu, int poison_after)
      : ResidualModelAbstract(std::move(state), 1, nu), poison_after_(poison_after) {}
  void calc(ResidualData& d, ConstVectorRef x, ConstVectorRef) const override {
    d.r[0] = ++calls_ > poison_after_ ? std::numeric_limits<double>::quiet_NaN() : x[0] - 10.0;
  }
  void calcDiff(ResidualData& d, ConstVectorRef, ConstVectorRef) const override {
    d.Rx.setZero();
    d.Rx(0, 0) = 1.0;
  }

 private:
  int poison_after_;
  mutable int calls_ = 0;  // a test model: evaluated by one thread
};

std::shared_ptr<ShootingProblem> poisonedProblem(int poison_after, int knot) {
  std::mt19937 rng(13);
  const int nx = 4, nu = 2, T = 10;
  auto state = std::make_shared<StateVector>(nx);
  std::vector<ShootingProblem::ModelPtr> running;
  for (int k = 0; k < T; ++k) {
    std::shared_ptr<CostSum> extra;
    if (k == knot) {
      extra = std::make_shared<CostSum>(state, nu);
      extra->addConstraint("poisoned", std::make_shared<PoisonedResidual>(state, nu, poison_after),
                           ConstraintSet::negativeOrthant(1), 1e-2);
    }
    running.push_back(std::make_shared<ActionModelLQ>(randomLQ(rng, nx, nu), extra));
  }
  return std::make_shared<ShootingProblem>(
      randomVector(rng, nx), running, std::make_shared<ActionModelLQ>(randomLQ(rng, nx, nu, true)));
}

bool policyFinite(const SolverProxDDP& s) {
  for (std::size_t k = 0; k < s.us().size(); ++k) {
    if (!s.us()[k].allFinite() || !s.K()[k].allFinite() || !s.k()[k].allFinite()) return false;
  }
  for (const auto& x : s.xs()) {
    if (!x.allFinite()) return false;
  }
  return true;
}

TEST(ProxDdpRobustness, NanInALineSearchTrialIsRejected) {
  // The first evaluation is clean (1 call of calc at the guess, 1 of calcDiff's activation);
  // every trial after it is NaN.
  SolverProxDDP solver(poisonedProblem(1, 4));
  solver.solve({}, {}, 5);
  EXPECT_TRUE(policyFinite(solver)) << "a NaN trial must not be accepted";
  for (const ProxIterate& it : solver.log()) EXPECT_EQ(it.step_length, 0.0);
}

TEST(ProxDdpRobustness, NanAtTheGuessGivesNoValidPolicy) {
  SolverProxDDP solver(poisonedProblem(0, 4));
  EXPECT_FALSE(solver.solve({}, {}, 5));
  EXPECT_FALSE(solver.gainsValid() && policyFinite(solver) && std::isfinite(solver.cost()))
      << "a NaN evaluation must be visible to the caller";
  EXPECT_FALSE(std::isfinite(solver.primalInfeasibility()));
}

}  // namespace
}  // namespace quadmpc::solver::test
