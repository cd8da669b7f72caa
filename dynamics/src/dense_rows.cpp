#include "dense_rows.hpp"

namespace quadmpc::dynamics::detail {

QUADMPC_SIMD_CLONES
void choleskySolveRows(const ContactMatrix& L, Eigen::Ref<RowMatrixX> Y) {
  const Eigen::Index n = Y.rows(), k = Y.cols(), ld = Y.outerStride(), lld = L.outerStride();
  double* y = Y.data();
  const double* l = L.data();             // column-major: L(i, j) = l[j·lld + i]
  for (Eigen::Index i = 0; i < n; ++i) {  // L·z = y: row i from the rows above, L's row i
    const RowRun above{y, ld, l + i, lld, static_cast<int>(i)};
    combineRows(y + i * ld, above, k, 1.0 / l[i * lld + i]);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ·x = z: from the rows below, L's column i
    const RowRun below{y + (i + 1) * ld, ld, l + i * lld + i + 1, 1, static_cast<int>(n - 1 - i)};
    combineRows(y + i * ld, below, k, 1.0 / l[i * lld + i]);
  }
}

QUADMPC_SIMD_CLONES
void subtractProductRows(const Eigen::Ref<const RowMatrixX>& A,
                         const Eigen::Ref<const RowMatrixX>& Y, Eigen::Ref<RowMatrixX> Z) {
  const int nr = static_cast<int>(Y.rows());
  for (Eigen::Index i = 0; i < Z.rows(); ++i) {
    const RowRun rows_of_y{Y.data(), Y.outerStride(), A.data() + i * A.outerStride(), 1, nr};
    combineRows(Z.data() + i * Z.outerStride(), rows_of_y, Z.cols());
  }
}

}  // namespace quadmpc::dynamics::detail
