// AlignedRowMatrix: storage on a cache line, Map behaviour, deep copies; and Data copies, whose
// derivative matrices are AlignedRowMatrix.
#include <gtest/gtest.h>

#include <cstdint>

#include "quadmpc/dynamics/aligned_rows.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;

namespace {

bool onCacheLine(const double* p) {
  return reinterpret_cast<std::uintptr_t>(p) % 64 == 0;
}

// Writes through a Ref, as the derivative solves do.
void fillRows(Eigen::Ref<qd::RowMatrixX> x) {
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) x(i, j) = static_cast<double>(10 * i + j);
  }
}

}  // namespace

TEST(AlignedRowMatrix, StartsOnACacheLineZeroedAtEverySize) {
  for (int rows = 1; rows <= 24; rows += 5) {
    for (int cols = 1; cols <= 40; cols += 3) {
      const qd::AlignedRowMatrix m(rows, cols);
      EXPECT_TRUE(onCacheLine(m.data())) << rows << " x " << cols;
      EXPECT_EQ(m.rows(), rows);
      EXPECT_EQ(m.cols(), cols);
      EXPECT_EQ(m.outerStride(), cols);
      EXPECT_EQ(m.cwiseAbs().maxCoeff(), 0.0);
    }
  }
  const qd::AlignedRowMatrix empty;
  EXPECT_EQ(empty.size(), 0);
}

TEST(AlignedRowMatrix, BehavesAsAMatrixOfItsSize) {
  qd::AlignedRowMatrix m(3, 5);
  fillRows(m);
  EXPECT_EQ(m(2, 4), 24.0);
  qd::AlignedRowMatrix twice(3, 5);
  twice = 2.0 * m;
  EXPECT_EQ(twice(1, 3), 26.0);
  fillRows(twice.rightCols(2));  // blocks go through Ref as well
  EXPECT_EQ(twice(0, 3), 0.0);
  EXPECT_EQ(twice(0, 2), 4.0);
  const qd::MatrixX dense = m;
  EXPECT_EQ(dense(1, 2), 12.0);
}

TEST(AlignedRowMatrix, CopiesAreDeepAndTakeTheOthersSize) {
  qd::AlignedRowMatrix m(4, 6);
  fillRows(m);
  qd::AlignedRowMatrix copy(m);
  EXPECT_NE(copy.data(), m.data());
  EXPECT_TRUE(onCacheLine(copy.data()));
  EXPECT_EQ(qd::RowMatrixX(copy), qd::RowMatrixX(m));
  copy(0, 0) = -1.0;
  EXPECT_EQ(m(0, 0), 0.0);

  qd::AlignedRowMatrix other(2, 3);
  other = m;  // a different size: reallocates
  EXPECT_EQ(other.rows(), 4);
  EXPECT_EQ(other.cols(), 6);
  EXPECT_TRUE(onCacheLine(other.data()));
  EXPECT_EQ(qd::RowMatrixX(other), qd::RowMatrixX(m));
  const double* storage = other.data();
  other = copy;  // the same size: in place
  EXPECT_EQ(other.data(), storage);
  EXPECT_EQ(other(0, 0), -1.0);
  other = other;  // self-assignment keeps everything
  EXPECT_EQ(other(0, 0), -1.0);
  EXPECT_EQ(other(3, 5), 35.0);
}

TEST(AlignedRowMatrix, DataCopiesOwnTheirDerivatives) {
  const qd::Model model = quadmpc::test::loadQ12();
  std::mt19937 rng(11);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = quadmpc::test::randomVector(model.nv, rng);
  const qd::VectorX tau = quadmpc::test::randomVector(model.nv, rng);
  qd::Data data(model);
  qd::computeABADerivatives(model, data, q, v, tau);
  const qd::RowMatrixX expected = data.ddq_dx;
  qd::Data copy(data);
  EXPECT_NE(copy.ddq_dx.data(), data.ddq_dx.data());
  EXPECT_TRUE(onCacheLine(copy.ddq_dx.data()));
  EXPECT_EQ(qd::RowMatrixX(copy.ddq_dx), expected);
  // Work on the copy leaves the original's results alone, and gives the same answer.
  qd::computeABADerivatives(model, copy, q, qd::VectorX(2.0 * v), tau);
  EXPECT_EQ(qd::RowMatrixX(data.ddq_dx), expected);
  qd::computeABADerivatives(model, copy, q, v, tau);
  EXPECT_EQ(qd::RowMatrixX(copy.ddq_dx), expected);
  copy = qd::Data(model);
  EXPECT_EQ(copy.ddq_dx.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(qd::RowMatrixX(data.ddq_dx), expected);
}
