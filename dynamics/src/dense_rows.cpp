#include "dense_rows.hpp"

#include <cmath>

namespace quadmpc::dynamics::detail {

QUADMPC_SIMD_CLONES
bool choleskyFactorize(ContactMatrix& A) {
  // Column by column (left-looking): column j below the diagonal is A's minus the earlier
  // columns weighted by row j of L, then scaled by 1/L(j, j). Column-major, so the columns are
  // the contiguous "rows" of the row kernels.
  const Eigen::Index n = A.rows(), ld = A.outerStride();
  double* a = A.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a[j * ld + j];
    for (Eigen::Index k = 0; k < j; ++k) d -= a[k * ld + j] * a[k * ld + j];
    if (!(d > 0.0)) return false;
    const double l_jj = std::sqrt(d);
    a[j * ld + j] = l_jj;
    const RowRun earlier{a + j + 1, ld, a + j, ld, static_cast<int>(j)};
    combineRows(a + j * ld + j + 1, earlier, n - j - 1, 1.0 / l_jj);
  }
  return true;
}

QUADMPC_SIMD_CLONES
void choleskySolveRows(const ContactMatrix& L, Eigen::Ref<RowMatrixX> Y) {
  const Eigen::Index n = Y.rows(), ld = Y.outerStride(), lld = L.outerStride();
  double* y = Y.data();
  const double* l = L.data();  // column-major: L(i, j) = l[j·lld + i]
  forEachColumnBlock(Y.cols(), [&]<int P>(Eigen::Index j) QUADMPC_INLINE_LAMBDA {
    for (Eigen::Index i = 0; i < n; ++i) {  // L·z = y: row i from the rows above, L's row i
      const RowRun above{y, ld, l + i, lld, static_cast<int>(i)};
      combineBlock<P, false>(y + i * ld, y + i * ld, above, j, 1.0 / l[i * lld + i]);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ·x = z: from the rows below, L's column i
      const RowRun below{y + (i + 1) * ld, ld, l + i * lld + i + 1, 1, static_cast<int>(n - 1 - i)};
      combineBlock<P, false>(y + i * ld, y + i * ld, below, j, 1.0 / l[i * lld + i]);
    }
  });
}

QUADMPC_SIMD_CLONES
void addProductRows(const Eigen::Ref<const RowMatrixX>& A, const Eigen::Ref<const RowMatrixX>& Y,
                    Eigen::Ref<RowMatrixX> Z) {
  const int nr = static_cast<int>(Y.rows());
  forEachColumnBlock(Z.cols(), [&]<int P>(Eigen::Index j) QUADMPC_INLINE_LAMBDA {
    for (Eigen::Index i = 0; i < Z.rows(); ++i) {
      const RowRun rows_of_y{Y.data(), Y.outerStride(), A.data() + i * A.outerStride(), 1, nr};
      double* z = Z.data() + i * Z.outerStride();
      combineBlock<P, true>(z, z, rows_of_y, j, 1.0);
    }
  });
}

}  // namespace quadmpc::dynamics::detail
