// The backward pass's dense kernels (dense_kernels.hpp) against Eigen's dense products and
// Cholesky, at the walking problem's sizes and at ragged ones (sizes that are not multiples of
// the kernels' four-row packs, blocks of larger matrices with an outer stride).
#include <gtest/gtest.h>

#include "dense_test_support.hpp"

#include <Eigen/Cholesky>
#include <random>

#include "quadmpc/solver/dense_kernels.hpp"

namespace quadmpc::solver::test {
namespace {

struct Sizes {
  int rows, inner, cols;
};

const Sizes kSizes[] = {{36, 18, 48}, {36, 12, 36}, {48, 18, 48}, {12, 6, 12}, {1, 1, 1},
                        {3, 5, 2},    {7, 3, 9},    {17, 13, 19}, {21, 1, 4},  {5, 0, 5}};

TEST(SolverDenseKernels, ProductsEqualTheDenseProducts) {
  std::mt19937 rng(11);
  for (const Sizes& s : kSizes) {
    // Blocks inside larger matrices: the outer strides differ from the row counts.
    Eigen::MatrixXd Cbig = random(s.rows + 3, s.cols + 2, rng);
    const Eigen::MatrixXd Abig = random(s.rows + 5, s.inner + 1, rng);
    const Eigen::MatrixXd Bbig = random(s.inner + 2, s.cols + 1, rng);
    auto C = Cbig.block(1, 1, s.rows, s.cols);
    const auto A = Abig.block(2, 1, s.rows, s.inner);
    const auto B = Bbig.block(1, 0, s.inner, s.cols);
    const Eigen::MatrixXd C0 = C;
    const Eigen::MatrixXd Cbig0 = Cbig;

    kernels::addProduct(C, A, B);
    EXPECT_LT(relative(C, C0 + A * B), 1e-14) << s.rows << "x" << s.inner << "x" << s.cols;
    C = C0;
    kernels::subtractProduct(C, A, B);
    EXPECT_LT(relative(C, C0 - A * B), 1e-14) << s.rows << "x" << s.inner << "x" << s.cols;

    // Lower part: on and below the diagonal as the dense product, the rest untouched.
    C = C0;
    kernels::addProduct(C, A, B, kernels::Part::kLower);
    const Eigen::MatrixXd full = C0 + A * B;
    for (int j = 0; j < s.cols; ++j) {
      for (int i = 0; i < s.rows; ++i) {
        if (i >= j) {
          EXPECT_NEAR(C(i, j), full(i, j), 1e-14 * std::max(1.0, std::abs(full(i, j))))
              << i << "," << j;
        } else {
          EXPECT_EQ(C(i, j), C0(i, j)) << i << "," << j;
        }
      }
    }
    C = C0;
    kernels::subtractProduct(C, A, B, kernels::Part::kLower);
    const Eigen::MatrixXd lower_dense = (C0 - A * B).triangularView<Eigen::Lower>();
    const Eigen::MatrixXd lower = C.triangularView<Eigen::Lower>();
    EXPECT_LT(relative(lower, lower_dense), 1e-14);
    // Nothing outside the block moved.
    C = C0;
    EXPECT_EQ(Cbig, Cbig0);
  }
}

TEST(SolverDenseKernels, MatrixVectorProducts) {
  std::mt19937 rng(12);
  const Eigen::MatrixXd A = random(36, 36, rng);
  const Eigen::VectorXd x = random(36, 1, rng);
  Eigen::VectorXd y = random(36, 1, rng);
  const Eigen::VectorXd y0 = y;
  kernels::addProduct(y, A, x);
  EXPECT_LT(relative(y, y0 + A * x), 1e-14);
  kernels::subtractProduct(y, A, x);
  EXPECT_LT(relative(y, y0), 1e-14);
}

TEST(SolverDenseKernels, CholeskyAndSolvesEqualEigen) {
  std::mt19937 rng(13);
  for (int n : {1, 2, 3, 5, 8, 12, 13, 18}) {
    const Eigen::MatrixXd G = random(n, n, rng);
    const Eigen::MatrixXd S = G * G.transpose() + n * Eigen::MatrixXd::Identity(n, n);
    // The strict upper triangle holds garbage: only the lower one may be read, and it stays.
    Eigen::MatrixXd A = S;
    A.triangularView<Eigen::StrictlyUpper>() = random(n, n, rng);
    const Eigen::MatrixXd upper0 = A.triangularView<Eigen::StrictlyUpper>();
    ASSERT_TRUE(kernels::choleskyInPlace(A)) << n;
    const Eigen::MatrixXd L = A.triangularView<Eigen::Lower>();
    EXPECT_LT(relative(L * L.transpose(), S), 1e-14) << n;
    const Eigen::MatrixXd L_eigen = S.llt().matrixL();
    EXPECT_LT(relative(L, L_eigen), 1e-13) << n;
    const Eigen::MatrixXd upper = A.triangularView<Eigen::StrictlyUpper>();
    EXPECT_EQ(upper, upper0) << n;

    // X·S⁻¹ on a block of a larger matrix, and S⁻¹·x.
    Eigen::MatrixXd Xbig = random(40, n + 2, rng);
    auto X = Xbig.block(2, 1, 36, n);
    const Eigen::MatrixXd X0 = X;
    kernels::solveRightCholesky(A, X);
    EXPECT_LT(relative(X * S, X0), 1e-12) << n;
    Eigen::VectorXd x = random(n, 1, rng);
    const Eigen::VectorXd x0 = x;
    kernels::solveCholesky(A, x);
    EXPECT_LT(relative(S * x, x0), 1e-12) << n;
  }
}

TEST(SolverDenseKernels, CholeskyRejectsIndefiniteAndNaN) {
  Eigen::MatrixXd A(3, 3);
  A << 4, 0, 0, 1, -1, 0, 0, 0, 1;  // lower triangle of an indefinite matrix
  EXPECT_FALSE(kernels::choleskyInPlace(A));
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(2, 2);
  EXPECT_FALSE(kernels::choleskyInPlace(Z));
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(2, 2);
  N(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(kernels::choleskyInPlace(N));
}

}  // namespace
}  // namespace quadmpc::solver::test
