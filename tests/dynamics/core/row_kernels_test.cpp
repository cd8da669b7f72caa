// The internal row kernels of the derivative solves (dynamics/src) against dense Eigen
// references, over every column-block width the sweeps dispatch on (1 to 40 columns).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "dense_rows.hpp"
#include "mass_solves.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;
using quadmpc::test::randomVector;
using quadmpc::test::relativeError;

namespace {

qd::RowMatrixX randomRows(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  qd::RowMatrixX x(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) x(i, j) = u(rng);
  }
  return x;
}

qd::ContactMatrix randomSpd(int n, std::mt19937& rng) {
  const qd::MatrixX a = randomRows(n, n, rng);
  qd::ContactMatrix spd = a * a.transpose();
  spd.diagonal().array() += 0.5;
  return spd;
}

TEST(RowKernels, CombineRowsFromMatchesTheDenseSumAtEveryWidth) {
  std::mt19937 rng(3);
  for (int n = 1; n <= 40; ++n) {
    for (const int count : {0, 1, 2, 5}) {
      const qd::RowMatrixX x = randomRows(count, n + 3, rng);  // padded rows: a stride ≠ n
      const qd::VectorX a = randomVector(2 * count + 1, rng);  // coefficients 2 apart
      const qd::RowMatrixX y0 = randomRows(1, n, rng);
      qd::RowMatrixX expected = y0;
      for (int k = 0; k < count; ++k) expected += a[2 * k] * x.row(k).head(n);
      expected *= -0.5;
      qd::RowMatrixX y = qd::RowMatrixX::Zero(1, n);
      const qd::detail::RowRun run{x.data(), x.outerStride(), a.data(), 2, count};
      qd::detail::combineRowsFrom<true>(y.data(), y0.data(), run, n, -0.5);
      EXPECT_LT(relativeError(y, expected), 1e-14) << "width " << n << ", " << count;
    }
  }
}

TEST(RowKernels, CholeskyFactorizeMatchesEigensLltAndRejectsIndefiniteMatrices) {
  std::mt19937 rng(5);
  for (const int n : {1, 2, 3, 7, 12, 24}) {
    const qd::ContactMatrix spd = randomSpd(n, rng);
    qd::ContactMatrix factor = spd;
    ASSERT_TRUE(qd::detail::choleskyFactorize(factor));
    const Eigen::LLT<qd::MatrixX> llt(spd);
    EXPECT_LT(relativeError(qd::MatrixX(factor.triangularView<Eigen::Lower>()),
                            qd::MatrixX(llt.matrixL())),
              1e-13)
        << n;
    qd::ContactMatrix indefinite = spd;
    indefinite(n - 1, n - 1) = -1.0;
    EXPECT_FALSE(qd::detail::choleskyFactorize(indefinite)) << n;
  }
}

TEST(RowKernels, CholeskySolveAndProductRowsMatchDenseAlgebra) {
  std::mt19937 rng(7);
  for (const int n : {1, 12, 24}) {
    qd::ContactMatrix factor = randomSpd(n, rng);
    const qd::MatrixX spd = factor;
    ASSERT_TRUE(qd::detail::choleskyFactorize(factor));
    for (int width = 1; width <= 40; width += 3) {
      qd::RowMatrixX y = randomRows(n, width, rng);
      const qd::MatrixX expected = spd.llt().solve(qd::MatrixX(y));
      qd::detail::choleskySolveRows(factor, y);
      EXPECT_LT(relativeError(qd::MatrixX(y), expected), 1e-12) << n << " x " << width;
      const qd::RowMatrixX a = randomRows(18, n, rng);
      qd::RowMatrixX z = randomRows(18, width, rng);
      const qd::MatrixX sum = z + a * y;
      qd::detail::addProductRows(a, y, z);
      EXPECT_LT(relativeError(qd::MatrixX(z), sum), 1e-14) << n << " x " << width;
    }
  }
}

// The branch-sparse -M⁻¹·rhs (out of place) against a dense solve, on a floating tree and a
// fixed-base chain.
TEST(RowKernels, NegatedMassSolveMatchesADenseSolve) {
  for (const qd::Model& model : {quadmpc::test::loadQ12(), quadmpc::test::loadArm7()}) {
    qd::Data data(model);
    std::mt19937 rng(11);
    qd::crba(model, data, qd::randomConfiguration(model, rng));
    qd::factorizeMassMatrix(model, data);
    const Eigen::LDLT<qd::MatrixX> dense(data.M);
    for (const int width : {1, 5, 12, 16, 2 * model.nv, 2 * model.nv + 1}) {
      const qd::RowMatrixX rhs = randomRows(model.nv, width, rng);
      qd::RowMatrixX x(model.nv, width);
      qd::detail::solveMassMatrixRowsNegated(model, data, rhs, x);
      const qd::MatrixX expected = -dense.solve(qd::MatrixX(rhs));
      EXPECT_LT(relativeError(qd::MatrixX(x), expected), 1e-11) << model.name << ", " << width;
    }
  }
}

// The free acceleration rides on the M⁻¹·Jᵀ solve unless the contact rows fill all its columns;
// either way contactDynamics is the damped KKT solution, written out densely here.
TEST(RowKernels, ContactDynamicsMatchesTheDenseFormulaWithFewAndWithAllContactRows) {
  const qd::Model model = quadmpc::test::loadQ12();
  qd::Data data(model);
  std::mt19937 rng(13);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng);
  const qd::VectorX tau = randomVector(model.nv, rng, 10.0);
  const char* const feet[] = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  for (const int count : {1, 4, qd::kMaxContacts}) {
    qd::ContactSet set;
    set.damping = 1e-3;  // two points per foot make J·M⁻¹·Jᵀ singular
    set.kd = 20.0;
    for (int c = 0; c < count; ++c) set.add(model.frameId(feet[c % 4]));
    qd::contactDynamics(model, data, q, v, tau, set);
    const int nr = set.rows();
    const qd::MatrixX J = data.Jc.topRows(nr);
    const Eigen::LDLT<qd::MatrixX> m(data.M);
    const qd::VectorX a_free = m.solve(tau - data.nle);
    qd::MatrixX delassus = J * m.solve(J.transpose());
    delassus.diagonal().array() += set.damping;
    const qd::VectorX lambda = -delassus.llt().solve(data.gamma + J * a_free);
    const qd::VectorX a = a_free + m.solve(J.transpose() * lambda);
    EXPECT_LT(relativeError(data.lambda, lambda), 1e-10) << count;
    EXPECT_LT(relativeError(data.ddq, a), 1e-10) << count;
  }
}

}  // namespace
