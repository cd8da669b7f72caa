// SolverProxDDP on constrained LQ problems, against solutions found without it: the dense KKT
// solve of the whole horizon (equalities), the dense solve on the active set checked by the KKT
// conditions (inequalities), and Box-FDDP (a torque box).
#include <gtest/gtest.h>

#include "constrained_lq.hpp"
#include "proxddp_history.hpp"
#include "quadmpc/solver/residual.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"

namespace quadmpc::solver::test {
namespace {

double relativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() == 0 && b.size() == 0) return 0.0;
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

// Tolerances for 1e-8 agreement. The gradient's rounding floor grows as 1/μ (about 1e-9 here at
// μ = 1e-6), so the dual tolerance stays above it.
void tighten(SolverProxDDP& solver) {
  solver.primal_tolerance = 1e-11;
  solver.dual_tolerance = 1e-8;
  solver.resetMultipliers();
}

TEST(ProxDdpLq, EqualityConstrainedMatchesTheDenseKkt) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    const ConstrainedLQ p = makeConstrainedLQ(rng, 6, 3, 12, 2, 2, ConstraintSet::Kind::kEquality);
    SolverProxDDP solver(p.problem);
    tighten(solver);
    ASSERT_TRUE(solver.solve({}, {}, 200))
        << "seed " << seed << ": " << solver.iterations() << " iterations, violation "
        << solver.primalInfeasibility() << history(solver);
    const DenseSolution dense = denseKKT(p);
    Eigen::VectorXd y;
    for (int k = 0; k <= p.T; ++k) {
      const auto K = static_cast<std::size_t>(k);
      EXPECT_LT(relativeError(solver.xs()[K], dense.xs[K]), 1e-8) << "x" << k;
      if (k < p.T) {
        EXPECT_LT(relativeError(solver.us()[K], dense.us[K]), 1e-8) << "u" << k;
      }
      solver.multipliers(k, y);
      EXPECT_LT(relativeError(y, dense.y[K]), 1e-8) << "constraint multipliers at knot " << k;
      // The co-state of x_k's defining row is −∂V/∂x_k (the value gradient the Riccati pass
      // returns), with the initial-state row's at k = 0.
      EXPECT_LT(relativeError(-solver.Vx()[K], dense.costates[K]), 1e-8) << "co-state " << k;
    }
    EXPECT_LT(solver.primalInfeasibility(), 1e-10);
  }
}

// The rows' multipliers are ≥ 0, the rows ≤ 0, and their products 0: the KKT conditions of a
// convex QP, which the dense solve on the active set must meet for its solution to be the
// optimum (and ProxDDP's must equal it).
TEST(ProxDdpLq, InequalityConstrainedMeetsTheKktConditionsOfItsActiveSet) {
  int active_rows = 0;
  for (unsigned seed : {4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    const ConstrainedLQ p =
        makeConstrainedLQ(rng, 5, 3, 15, 4, 3, ConstraintSet::Kind::kNegativeOrthant);
    SolverProxDDP solver(p.problem);
    tighten(solver);
    ASSERT_TRUE(solver.solve({}, {}, 300)) << "seed " << seed << history(solver);
    std::vector<std::vector<int>> active(static_cast<std::size_t>(p.T + 1));
    Eigen::VectorXd y;
    for (int k = 0; k <= p.T; ++k) {
      solver.multipliers(k, y);
      for (int i = 0; i < y.size(); ++i) {
        if (y[i] > 1e-7) active[static_cast<std::size_t>(k)].push_back(i);
      }
      active_rows += static_cast<int>(active[static_cast<std::size_t>(k)].size());
    }
    const DenseSolution dense = denseKKT(p, active);
    for (int k = 0; k <= p.T; ++k) {
      const auto K = static_cast<std::size_t>(k);
      // Primal feasibility of every row, dual feasibility and complementarity of the dense one.
      Eigen::VectorXd r = p.C[K] * dense.xs[K] + p.d[K];
      if (k < p.T) r += p.D[K] * dense.us[K];
      for (int i = 0; i < r.size(); ++i) {
        EXPECT_LT(r[i], 1e-9) << "knot " << k << " row " << i;
        EXPECT_GT(dense.y[K][i], -1e-9) << "knot " << k << " row " << i;
        EXPECT_LT(std::abs(r[i] * dense.y[K][i]), 1e-9);
      }
      EXPECT_LT(relativeError(solver.xs()[K], dense.xs[K]), 1e-6) << "x" << k;
      if (k < p.T) {
        EXPECT_LT(relativeError(solver.us()[K], dense.us[K]), 1e-6) << "u" << k;
      }
      solver.multipliers(k, y);
      EXPECT_LT(relativeError(y, dense.y[K]), 1e-6) << "multipliers at knot " << k;
    }
  }
  EXPECT_GT(active_rows, 5) << "the problems should have active rows to test";
}

// A control box as a constraint (ResidualControl ∈ box) against Box-FDDP's projected Newton.
TEST(ProxDdpLq, TorqueBoxAgreesWithBoxFddp) {
  std::mt19937 rng(7);
  const int nx = 4, nu = 2, T = 20;
  const Eigen::Vector2d lb(-0.3, -0.2), ub(0.25, 0.3);
  std::vector<LinearQuadraticTerms> knots;
  for (int k = 0; k <= T; ++k) knots.push_back(randomLQ(rng, nx, nu, k == T));
  // Pull the unconstrained optimum outside the box.
  for (int k = 0; k < T; ++k) knots[static_cast<std::size_t>(k)].r *= 4.0;
  const Eigen::VectorXd x0 = randomVector(rng, nx, 2.0);
  auto state = std::make_shared<StateVector>(nx);
  std::vector<ShootingProblem::ModelPtr> boxed, constrained;
  for (int k = 0; k < T; ++k) {
    auto model = std::make_shared<ActionModelLQ>(knots[static_cast<std::size_t>(k)]);
    model->setControlBounds(lb, ub);
    boxed.push_back(model);
    auto extra = std::make_shared<CostSum>(state, nu);
    extra->addConstraint("torque_box",
                         std::make_shared<ResidualControl>(state, Eigen::VectorXd::Zero(nu)),
                         ConstraintSet::box(lb, ub), 1e-2);
    constrained.push_back(
        std::make_shared<ActionModelLQ>(knots[static_cast<std::size_t>(k)], extra));
  }
  auto terminal = std::make_shared<ActionModelLQ>(knots.back());
  SolverBoxFDDP box(std::make_shared<ShootingProblem>(x0, boxed, terminal));
  box.th_stop = 1e-16;
  box.solve({}, {}, 300);
  SolverProxDDP prox(std::make_shared<ShootingProblem>(x0, constrained, terminal));
  tighten(prox);
  ASSERT_TRUE(prox.solve({}, {}, 300)) << history(prox);
  int at_bound = 0;
  for (int k = 0; k < T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    EXPECT_LT(relativeError(prox.us()[K], box.us()[K]), 1e-6) << "u" << k;
    for (int i = 0; i < nu; ++i) {
      EXPECT_GE(prox.us()[K][i], lb[i] - 1e-9);
      EXPECT_LE(prox.us()[K][i], ub[i] + 1e-9);
      if (std::abs(box.us()[K][i] - lb[i]) < 1e-9 || std::abs(box.us()[K][i] - ub[i]) < 1e-9) {
        ++at_bound;
      }
    }
  }
  EXPECT_GT(at_bound, 3) << "the box should bind";
}

// Without constraints ProxDDP is FDDP: the LQ optimum in one step.
TEST(ProxDdpLq, UnconstrainedIsFddp) {
  std::mt19937 rng(8);
  auto problem = randomLQProblem(rng, 5, 2, 10);
  SolverFDDP fddp(problem);
  fddp.solve({}, {}, 5);
  const auto xs = fddp.xs();
  SolverProxDDP prox(problem);
  prox.dual_tolerance = 1e-9;
  ASSERT_TRUE(prox.solve({}, {}, 5));
  for (std::size_t k = 0; k < xs.size(); ++k) EXPECT_LT(relativeError(prox.xs()[k], xs[k]), 1e-10);
  EXPECT_EQ(prox.primalInfeasibility(), 0.0);
}

}  // namespace
}  // namespace quadmpc::solver::test
