// The factored transition Jacobians of the Euler knots (TransitionFactors) on the walking
// problem: they reproduce the dense Fx, Fu, and the backward pass that uses them gives the same
// value function and gains as the dense one.
#include <gtest/gtest.h>

#include "dense_test_support.hpp"

#include <limits>
#include <random>
#include <vector>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"
#include "quadmpc/solver/solver_fddp.hpp"
#include "quadmpc/solver/transition_products.hpp"

namespace quadmpc::solver::test {
namespace {

// [Fx Fu] = [Jx 0] + Jδ·([N 0] + H·[Ax Au]) formed densely, independently of the knots' code.
Eigen::MatrixXd denseFromFactors(const TransitionFactors& f) {
  const int nv = static_cast<int>(f.Ax->rows());
  const int ndx = 2 * nv;
  const int nu = static_cast<int>(f.Au->cols());
  const int nb = f.nb;
  Eigen::MatrixXd Jx = Eigen::MatrixXd::Identity(ndx, ndx);
  Eigen::MatrixXd Jdx = Eigen::MatrixXd::Identity(ndx, ndx);
  Jx.topLeftCorner(nb, nb) = f.Jx->topLeftCorner(nb, nb);
  Jdx.topLeftCorner(nb, nb) = f.Jdx->topLeftCorner(nb, nb);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(ndx, ndx + nu);
  N.block(0, nv, nv, nv).diagonal().setConstant(f.c);
  Eigen::MatrixXd H(ndx, nv);
  H << f.hq * Eigen::MatrixXd::Identity(nv, nv), f.hv * Eigen::MatrixXd::Identity(nv, nv);
  Eigen::MatrixXd M(nv, ndx + nu);
  M << *f.Ax, *f.Au;
  Eigen::MatrixXd F = Jdx * (N + H * M);
  F.leftCols(ndx) += Jx;
  return F;
}

TEST(SolverTransitionFactors, ReproduceTheDenseEulerJacobians) {
  const WalkingBenchmark walk = q12Walk();
  auto& problem = *walk.problem;
  problem.calc(walk.xs, walk.us);
  problem.calcDiff(walk.xs, walk.us);
  int factored = 0;
  for (int k = 0; k < problem.T(); ++k) {
    const ActionDataAbstract& d = problem.runningData(k);
    if (!d.factors.valid) continue;
    ++factored;
    EXPECT_EQ(d.factors.nb, 6);
    Eigen::MatrixXd F(d.Fx.rows(), d.Fx.cols() + d.Fu.cols());
    F << d.Fx, d.Fu;
    EXPECT_LT(relative(denseFromFactors(d.factors), F), 1e-13) << "knot " << k;
  }
  EXPECT_EQ(factored, problem.T() - 3);  // every contact knot; the impulse knots are dense
}

// With the factors alone asked for, calcDiff leaves the dense Fx, Fu of the factored knots as
// they were (NaN here) and fills the same factors; knots without factors still form them.
TEST(SolverTransitionFactors, FactorsAloneLeaveTheDenseJacobiansUnformed) {
  const WalkingBenchmark walk = q12Walk();
  auto& problem = *walk.problem;
  problem.calc(walk.xs, walk.us);
  problem.calcDiff(walk.xs, walk.us);
  std::vector<Eigen::MatrixXd> dense_factors;  // [Jx_nb Jδ_nb; Ax Au] per knot, dense pass
  auto stacked = [](const TransitionFactors& f) {
    const int nb = f.nb;
    Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2 * nb + f.Ax->rows(), f.Ax->cols() + f.Au->cols());
    s.topLeftCorner(nb, nb) = f.Jx->topLeftCorner(nb, nb);
    s.block(nb, 0, nb, nb) = f.Jdx->topLeftCorner(nb, nb);
    s.bottomRows(f.Ax->rows()) << *f.Ax, *f.Au;
    return s;
  };
  for (int k = 0; k < problem.T(); ++k) {
    ActionDataAbstract& d = problem.runningData(k);
    dense_factors.push_back(d.factors.valid ? stacked(d.factors) : Eigen::MatrixXd());
    d.Fx.setConstant(std::numeric_limits<double>::quiet_NaN());
    d.Fu.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  problem.setDenseTransitions(false);
  EXPECT_FALSE(problem.denseTransitions());
  problem.calcDiff(walk.xs, walk.us);
  for (int k = 0; k < problem.T(); ++k) {
    const ActionDataAbstract& d = problem.runningData(k);
    EXPECT_FALSE(d.dense_transitions);
    if (d.factors.valid) {
      EXPECT_TRUE(d.Fx.array().isNaN().all()) << "knot " << k;
      EXPECT_TRUE(d.Fu.array().isNaN().all()) << "knot " << k;
      EXPECT_EQ(stacked(d.factors), dense_factors[static_cast<std::size_t>(k)]) << "knot " << k;
    } else {
      EXPECT_TRUE(d.Fx.allFinite()) << "knot " << k;  // an impulse knot: dense only
    }
  }
  // A solve sets what it reads: the factors only, or the dense Jacobians.
  SolverFDDP solver(walk.problem);
  solver.solve(walk.xs, walk.us, 1);
  EXPECT_FALSE(problem.denseTransitions());
  solver.use_transition_factors = false;
  solver.solve(walk.xs, walk.us, 1);
  EXPECT_TRUE(problem.denseTransitions());
  for (int k = 0; k < problem.T(); ++k) {
    EXPECT_TRUE(problem.runningData(k).Fx.allFinite()) << "knot " << k;
  }
}

// One knot: Q += [Fx Fu]ᵀ·V'·[Fx Fu], q += [Fx Fu]ᵀ·v' from the factors equal the dense products,
// for a random symmetric V' of the value function's scale and a random (unsymmetric) Q0, so a
// block written from the wrong triangle would show.
TEST(SolverTransitionFactors, KnotProductsEqualTheDenseProducts) {
  const WalkingBenchmark walk = q12Walk();
  auto& problem = *walk.problem;
  problem.calc(walk.xs, walk.us);
  problem.calcDiff(walk.xs, walk.us);
  const int ndx = problem.ndx();
  TransitionProducts products(ndx, problem.nuMax());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int k = 0; k < problem.T(); ++k) {
    const ActionDataAbstract& d = problem.runningData(k);
    if (!d.factors.valid) continue;
    const int m = ndx + static_cast<int>(d.Fu.cols());
    Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(ndx, ndx, [&] { return uni(rng); });
    const Eigen::MatrixXd V = 1e4 * (A * A.transpose());
    const Eigen::VectorXd v = Eigen::VectorXd::NullaryExpr(ndx, [&] { return 1e3 * uni(rng); });
    Eigen::MatrixXd F(ndx, m);
    F << d.Fx, d.Fu;
    const Eigen::MatrixXd Q0 = Eigen::MatrixXd::NullaryExpr(m, m, [&] { return uni(rng); });
    const Eigen::VectorXd q0 = Eigen::VectorXd::NullaryExpr(m, [&] { return uni(rng); });
    const Eigen::MatrixXd Q_dense = Q0 + F.transpose() * V * F;
    const Eigen::VectorXd q_dense = q0 + F.transpose() * v;
    // The blocks the backward pass keeps: Qxx and Quu by their lower triangles, Qxu whole.
    Eigen::MatrixXd Qxx = Q0.topLeftCorner(ndx, ndx);
    Eigen::MatrixXd Qxu = Q0.topRightCorner(ndx, m - ndx);
    Eigen::MatrixXd Quu = Q0.bottomRightCorner(m - ndx, m - ndx);
    Eigen::VectorXd qx = q0.head(ndx);
    Eigen::VectorXd qu = q0.tail(m - ndx);
    products.accumulate(d.factors, V, v, QBlocks{Qxx, Qxu, Quu, qx, qu});
    auto lower = [](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
      return X.triangularView<Eigen::Lower>();
    };
    auto strictlyUpper = [](const Eigen::MatrixXd& X) -> Eigen::MatrixXd {
      return X.triangularView<Eigen::StrictlyUpper>();
    };
    EXPECT_LT(relative(lower(Qxx), lower(Q_dense.topLeftCorner(ndx, ndx))), 1e-12) << "knot " << k;
    EXPECT_LT(relative(Qxu, Q_dense.topRightCorner(ndx, m - ndx)), 1e-12) << "knot " << k;
    EXPECT_LT(relative(lower(Quu), lower(Q_dense.bottomRightCorner(m - ndx, m - ndx))), 1e-12)
        << "knot " << k;
    EXPECT_LT(relative(qx, q_dense.head(ndx)), 1e-12) << "knot " << k;
    EXPECT_LT(relative(qu, q_dense.tail(m - ndx)), 1e-12) << "knot " << k;
    // The strict upper triangles of the diagonal blocks are left as they were.
    EXPECT_EQ(strictlyUpper(Qxx), strictlyUpper(Q0.topLeftCorner(ndx, ndx))) << "knot " << k;
    EXPECT_EQ(strictlyUpper(Quu), strictlyUpper(Q0.bottomRightCorner(m - ndx, m - ndx)))
        << "knot " << k;
  }
}

// The whole backward pass: the rounding differences of the knots' products accumulate over 107
// knots and are amplified by Quu⁻¹ (weights up to 1e7 around the touchdowns), hence the looser
// bounds than the per-knot 1e-12.
TEST(SolverTransitionFactors, BackwardPassEqualsTheDensePath) {
  const WalkingBenchmark walk = q12Walk();
  SolverFDDP dense(walk.problem);
  dense.use_transition_factors = false;
  SolverFDDP factored(walk.problem);
  // Away from the guess too: the second iteration starts from an infeasible trajectory.
  for (int iters : {1, 2}) {
    dense.solve(walk.xs, walk.us, iters);
    factored.solve(walk.xs, walk.us, iters);
    ASSERT_EQ(dense.iterations(), factored.iterations());
    for (std::size_t k = 0; k < dense.Vxx().size(); ++k) {
      EXPECT_LT(relative(factored.Vxx()[k], dense.Vxx()[k]), 1e-10) << "knot " << k;
      EXPECT_LT(relative(factored.Vx()[k], dense.Vx()[k]), 1e-10) << "knot " << k;
    }
    for (std::size_t k = 0; k < dense.K().size(); ++k) {
      EXPECT_LT(relative(factored.K()[k], dense.K()[k]), 1e-9) << "knot " << k;
      EXPECT_LT(relative(factored.k()[k], dense.k()[k]), 1e-9) << "knot " << k;
    }
    EXPECT_LT(std::abs(factored.cost() - dense.cost()), 1e-10 * std::abs(dense.cost()));
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
