// TransitionProducts (transition_products.hpp) on random factors against the products of the
// dense [Fx Fu], at sizes the walking problem never has: row counts that are not multiples of the
// four-row packs, an odd number of controls (a column block left over), no floating base (nb = 0)
// or a base block as large as nv, controls fewer than the work space was sized for, and Q blocks
// that are views into larger matrices (outer strides different from the row counts).
#include <gtest/gtest.h>

#include "dense_test_support.hpp"

#include <random>

#include "quadmpc/solver/transition_products.hpp"

namespace quadmpc::solver::test {
namespace {

// The factors of one knot and the dense [Fx Fu] = [Jx 0] + Jδ·([N 0] + H·[Ax Au]) they stand for.
struct RandomKnot {
  Eigen::MatrixXd Jx, Jdx;  // ndx × ndx; only the leading nb × nb blocks are read
  RowMatrixXd Ax, Au;
  TransitionFactors factors;
  Eigen::MatrixXd F;

  RandomKnot(int nv, int nb, int nu, std::mt19937& rng) {
    const int ndx = 2 * nv;
    // Entries outside the leading blocks are garbage: the products must not read them.
    Jx = 1e3 * random(ndx, ndx, rng);
    Jdx = 1e3 * random(ndx, ndx, rng);
    Jx.topLeftCorner(nb, nb) = random(nb, nb, rng);
    Jdx.topLeftCorner(nb, nb) = random(nb, nb, rng);
    Ax = random(nv, ndx, rng);
    Au = random(nv, nu, rng);
    std::uniform_real_distribution<double> uni(0.5, 1.5);
    factors.valid = true;
    factors.nb = nb;
    factors.c = uni(rng);
    factors.hq = uni(rng);
    factors.hv = uni(rng);
    factors.Jx = &Jx;
    factors.Jdx = &Jdx;
    factors.Ax = &Ax;
    factors.Au = &Au;

    Eigen::MatrixXd Jx_dense = Eigen::MatrixXd::Identity(ndx, ndx);
    Eigen::MatrixXd Jdx_dense = Eigen::MatrixXd::Identity(ndx, ndx);
    Jx_dense.topLeftCorner(nb, nb) = Jx.topLeftCorner(nb, nb);
    Jdx_dense.topLeftCorner(nb, nb) = Jdx.topLeftCorner(nb, nb);
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(ndx, ndx + nu);
    N.block(0, nv, nv, nv).diagonal().setConstant(factors.c);
    Eigen::MatrixXd H(ndx, nv);
    H << factors.hq * Eigen::MatrixXd::Identity(nv, nv),
        factors.hv * Eigen::MatrixXd::Identity(nv, nv);
    Eigen::MatrixXd M(nv, ndx + nu);
    M << Ax, Au;
    F = Jdx_dense * (N + H * M);
    F.leftCols(ndx) += Jx_dense;
  }
};

struct Sizes {
  int nv, nb, nu, nu_max;
};

// The walking problem's sizes first, then ragged ones.
const Sizes kSizes[] = {{18, 6, 12, 12}, {7, 3, 5, 5},    {7, 0, 5, 5}, {7, 3, 5, 9}, {1, 1, 1, 1},
                        {1, 0, 2, 3},    {2, 2, 3, 3},    {5, 5, 4, 4}, {9, 4, 7, 8}, {13, 6, 1, 1},
                        {11, 0, 6, 6},   {18, 6, 13, 13}, {6, 3, 0, 2}};

TEST(SolverTransitionProducts, EqualTheDenseProductsAtRaggedSizes) {
  std::mt19937 rng(17);
  for (const Sizes& s : kSizes) {
    const int ndx = 2 * s.nv, nu = s.nu, m = ndx + nu;
    const RandomKnot knot(s.nv, s.nb, nu, rng);
    const Eigen::MatrixXd A = random(ndx, ndx, rng);
    const Eigen::MatrixXd V = 1e2 * (A * A.transpose());
    const Eigen::VectorXd v = 1e2 * random(ndx, 1, rng);

    // Q's blocks inside larger matrices, with entries around them that must stay as they were.
    const Eigen::MatrixXd big0 = random(m + 5, m + 3, rng);
    Eigen::MatrixXd big = big0;
    auto Qxx = big.block(2, 1, ndx, ndx);
    auto Qxu = big.block(2, 1 + ndx, ndx, nu);
    auto Quu = big.block(2 + ndx, 1 + ndx, nu, nu);
    Eigen::VectorXd q0 = random(m, 1, rng);
    Eigen::VectorXd q = q0;
    const Eigen::MatrixXd Q0 = big0.block(2, 1, m, m);

    TransitionProducts products(ndx, s.nu_max);
    products.accumulate(knot.factors, V, v, QBlocks{Qxx, Qxu, Quu, q.head(ndx), q.tail(nu)});

    const Eigen::MatrixXd Q_dense = Q0 + knot.F.transpose() * V * knot.F;
    const Eigen::VectorXd q_dense = q0 + knot.F.transpose() * v;
    const Eigen::MatrixXd lower_xx = Qxx.triangularView<Eigen::Lower>();
    const Eigen::MatrixXd lower_uu = Quu.triangularView<Eigen::Lower>();
    const Eigen::MatrixXd dense_xx = Q_dense.topLeftCorner(ndx, ndx).triangularView<Eigen::Lower>();
    const Eigen::MatrixXd dense_uu =
        Q_dense.bottomRightCorner(nu, nu).triangularView<Eigen::Lower>();
    SCOPED_TRACE(testing::Message() << "nv " << s.nv << ", nb " << s.nb << ", nu " << nu);
    EXPECT_LT(relative(lower_xx, dense_xx), 1e-12);
    EXPECT_LT(relative(Qxu, Q_dense.topRightCorner(ndx, nu)), 1e-12);
    EXPECT_LT(relative(lower_uu, dense_uu), 1e-12);
    EXPECT_LT(relative(q, q_dense), 1e-12);

    // Nothing outside the kept entries is written: the strict upper triangles of Qxx and Quu,
    // Qux, and the rows and columns around the blocks keep their values exactly.
    Eigen::MatrixXd untouched = big;
    untouched.block(2, 1, ndx, ndx).triangularView<Eigen::Lower>() =
        big0.block(2, 1, ndx, ndx).triangularView<Eigen::Lower>();
    untouched.block(2, 1 + ndx, ndx, nu) = big0.block(2, 1 + ndx, ndx, nu);
    untouched.block(2 + ndx, 1 + ndx, nu, nu).triangularView<Eigen::Lower>() =
        big0.block(2 + ndx, 1 + ndx, nu, nu).triangularView<Eigen::Lower>();
    EXPECT_EQ(untouched, big0);
  }
}

// The work space is reused from knot to knot: a second knot with other factors (and fewer
// controls) gives its own products, not a mix with the first knot's.
TEST(SolverTransitionProducts, ReusedWorkSpaceForgetsThePreviousKnot) {
  std::mt19937 rng(23);
  const int nv = 7, ndx = 2 * nv;
  TransitionProducts products(ndx, 5);
  for (const int nu : {5, 3}) {
    const RandomKnot knot(nv, nu == 5 ? 3 : 0, nu, rng);
    const Eigen::MatrixXd A = random(ndx, ndx, rng);
    const Eigen::MatrixXd V = A * A.transpose();
    const Eigen::VectorXd v = random(ndx, 1, rng);
    Eigen::MatrixXd Qxx = Eigen::MatrixXd::Zero(ndx, ndx);
    Eigen::MatrixXd Qxu = Eigen::MatrixXd::Zero(ndx, nu);
    Eigen::MatrixXd Quu = Eigen::MatrixXd::Zero(nu, nu);
    Eigen::VectorXd qx = Eigen::VectorXd::Zero(ndx);
    Eigen::VectorXd qu = Eigen::VectorXd::Zero(nu);
    products.accumulate(knot.factors, V, v, QBlocks{Qxx, Qxu, Quu, qx, qu});
    const Eigen::MatrixXd Q_dense = knot.F.transpose() * V * knot.F;
    const Eigen::MatrixXd dense_xx = Q_dense.topLeftCorner(ndx, ndx).triangularView<Eigen::Lower>();
    const Eigen::MatrixXd dense_uu =
        Q_dense.bottomRightCorner(nu, nu).triangularView<Eigen::Lower>();
    EXPECT_LT(relative(Qxx, dense_xx), 1e-12) << "nu " << nu;
    EXPECT_LT(relative(Qxu, Q_dense.topRightCorner(ndx, nu)), 1e-12) << "nu " << nu;
    EXPECT_LT(relative(Quu, dense_uu), 1e-12) << "nu " << nu;
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
