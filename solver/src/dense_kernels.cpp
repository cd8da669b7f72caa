#include "quadmpc/solver/dense_kernels.hpp"

#include <cmath>

#include "column_sweeps.hpp"

namespace quadmpc::solver::kernels {
namespace {

using Index = Eigen::Index;
using detail::sweep;
using detail::Terms;

QUADMPC_SOLVER_CLONES
void addProductColumns(double* C, Index ldc, const double* A, Index lda, const double* B, Index ldb,
                       Index rows, Index inner, Index cols, bool lower, bool subtract) {
  for (Index j = 0; j < cols; ++j) {
    const Terms t{A, lda, B + j * ldb, 1, inner};
    if (subtract) {
      sweep<true>(C + j * ldc, t, lower ? j : 0, rows);
    } else {
      sweep<false>(C + j * ldc, t, lower ? j : 0, rows);
    }
  }
}

// Left-looking: column j is finished from the columns of L before it, one sweep down the column.
QUADMPC_SOLVER_CLONES
bool choleskyColumns(double* A, Index lda, Index n) {
  for (Index j = 0; j < n; ++j) {
    double* col = A + j * lda;
    double d = col[j];
    for (Index l = 0; l < j; ++l) d -= A[l * lda + j] * A[l * lda + j];
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    col[j] = d;
    // A(j+1:n, j) ← (A(j+1:n, j) − Σₗ L(j+1:n, l)·L(j, l)) / L(j, j), l < j.
    sweep<true>(col, Terms{A, lda, A + j, lda, j}, j + 1, n, 1.0 / d);
  }
  return true;
}

// X·L⁻ᵀ column by column forwards (Z(:, c) = (X(:, c) − Σ_{l<c} Z(:, l)·L(c, l)) / L(c, c)), then
// ·L⁻¹ backwards (W(:, c) = (Z(:, c) − Σ_{l>c} W(:, l)·L(l, c)) / L(c, c)), in place.
QUADMPC_SOLVER_CLONES
void solveRightColumns(const double* L, Index ldl, double* X, Index ldx, Index rows, Index n) {
  for (Index c = 0; c < n; ++c) {
    sweep<true>(X + c * ldx, Terms{X, ldx, L + c, ldl, c}, 0, rows, 1.0 / L[c * ldl + c]);
  }
  for (Index c = n - 1; c >= 0; --c) {
    const Terms t{X + (c + 1) * ldx, ldx, L + c * ldl + c + 1, 1, n - 1 - c};
    sweep<true>(X + c * ldx, t, 0, rows, 1.0 / L[c * ldl + c]);
  }
}

}  // namespace

void addProduct(MatrixRef C, ConstMatrixRef A, ConstMatrixRef B, Part part) {
  eigen_assert(A.rows() == C.rows() && B.cols() == C.cols() && A.cols() == B.rows());
  addProductColumns(C.data(), C.outerStride(), A.data(), A.outerStride(), B.data(), B.outerStride(),
                    C.rows(), A.cols(), C.cols(), part == Part::kLower, false);
}

void subtractProduct(MatrixRef C, ConstMatrixRef A, ConstMatrixRef B, Part part) {
  eigen_assert(A.rows() == C.rows() && B.cols() == C.cols() && A.cols() == B.rows());
  addProductColumns(C.data(), C.outerStride(), A.data(), A.outerStride(), B.data(), B.outerStride(),
                    C.rows(), A.cols(), C.cols(), part == Part::kLower, true);
}

bool choleskyInPlace(MatrixRef A) {
  eigen_assert(A.rows() == A.cols());
  return choleskyColumns(A.data(), A.outerStride(), A.rows());
}

void solveRightCholesky(ConstMatrixRef L, MatrixRef X) {
  eigen_assert(L.rows() == L.cols() && X.cols() == L.rows());
  solveRightColumns(L.data(), L.outerStride(), X.data(), X.outerStride(), X.rows(), X.cols());
}

void solveCholesky(ConstMatrixRef L, VectorRef x) {
  const Index n = x.size();
  eigen_assert(L.rows() == n && L.cols() == n);
  for (Index i = 0; i < n; ++i) {
    double s = x[i];
    for (Index l = 0; l < i; ++l) s -= L(i, l) * x[l];
    x[i] = s / L(i, i);
  }
  for (Index i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (Index l = i + 1; l < n; ++l) s -= L(l, i) * x[l];
    x[i] = s / L(i, i);
  }
}

}  // namespace quadmpc::solver::kernels
