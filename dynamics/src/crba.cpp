#include "quadmpc/dynamics/crba.hpp"

#include "dense_rows.hpp"
#include "mass_solves.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {

const MatrixX& crba(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q) {
  // World-frame variant (world_passes.cpp): composite inertias add without transforms, and
  // M(j, k) is the projection of dof k's composite momentum on the world column of dof j.
  // Velocities do not matter to M; zero keeps the pass from reading stale ones.
  data.tmp_nv.setZero();
  detail::kinematicsPass(model, data, q, data.tmp_nv, false);
  detail::compositePass(model, data, false, false, data.tmp_nv);
  return data.M;
}

QUADMPC_SIMD_CLONES
void factorizeMassMatrix(const Model& model, Data& data) {
  // The elimination runs on the upper triangle, down its contiguous columns: eliminating dof k
  // updates each column i ≺ k by a multiple of column k along i's path. Column k is final once
  // k is reached, so the upper triangle ends holding D_k·L(k, i) (and D on the diagonal), which
  // the row solves read; L itself goes to the lower triangle.
  MatrixX& H = data.Mfactor;
  H = data.M;
  const int* parent = model.dof_parent.data();
  double* h = H.data();
  const Eigen::Index ld = H.outerStride();
  for (int k = model.nv - 1; k >= 0; --k) {
    const double* col_k = h + k * ld;
    const double inv_d = 1.0 / col_k[k];
    for (int i = parent[k]; i >= 0; i = parent[i]) {
      const double a = col_k[i] * inv_d;  // L(k, i)
      double* col_i = h + i * ld;
      for (int j = i; j >= 0; j = parent[j]) col_i[j] -= a * col_k[j];
      H(k, i) = a;
    }
  }
}

void solveMassMatrix(const Model& model, const Data& data, Eigen::Ref<MatrixX> x) {
  // Column by column with raw loops: each column is contiguous, and the branch walk touches
  // only ancestor pairs, which Eigen's row expressions would turn into strided row updates.
  const MatrixX& H = data.Mfactor;
  const int* parent = model.dof_parent.data();
  const int n = model.nv;
  const double* h = H.data();
  const Eigen::Index ld = H.outerStride();
  for (Eigen::Index col = 0; col < x.cols(); ++col) {
    double* xc = x.col(col).data();
    for (int i = n - 1; i >= 0; --i) {  // Lᵀ·y = x
      const double xi = xc[i];
      if (xi == 0.0) continue;
      for (int j = parent[i]; j >= 0; j = parent[j]) xc[j] -= h[j * ld + i] * xi;
    }
    for (int i = 0; i < n; ++i) xc[i] /= h[i * ld + i];  // D
    for (int i = 0; i < n; ++i) {                        // L·x = z
      double xi = xc[i];
      for (int j = parent[i]; j >= 0; j = parent[j]) xi -= h[j * ld + i] * xc[j];
      xc[i] = xi;
    }
  }
}

namespace {

// x ← M⁻¹·(±rhs), rows finished in one sweep each (dense_rows.hpp); rhs may be x itself. For
// Lᵀ, the rows coupled to dof i are its descendants, the contiguous range after it, with the
// coefficients D_c·L(c, i) that the factorization leaves in row i of the upper triangle; the
// rows then hold D⁻¹·L⁻ᵀ·x. For L, they are its ancestors, a few contiguous runs along the
// dof_parent walk. The sign is folded into the first pass's scale: -(rhs + Σ)/D.
template <bool kNegate>
QUADMPC_INLINE void massSolveRows(const Model& model, const Data& data, const double* rhs,
                                  Eigen::Index rhs_ld, double* rows, Eigen::Index ld,
                                  Eigen::Index k) {
  const MatrixX& H = data.Mfactor;
  const int* parent = model.dof_parent.data();
  const int* subtree_end = data.dof_subtree_end.data();
  const int* run_start = data.dof_run_start.data();
  const int n = model.nv;
  const double* h = H.data();  // column-major: H(i, j) = h[j·hld + i]
  const Eigen::Index hld = H.outerStride();
  // Columns are independent: the whole solve runs per column block.
  detail::forEachColumnBlock(k, [&]<int P>(Eigen::Index j) QUADMPC_INLINE_LAMBDA {
    for (int i = n - 1; i >= 0; --i) {  // Lᵀ·y = x, kept as D⁻¹·y
      const detail::RowRun descendants{rows + (i + 1) * ld, ld, h + (i + 1) * hld + i, hld,
                                       subtree_end[i] - i - 1};
      const double inv_d = 1.0 / h[i * hld + i];
      detail::combineBlock<P, kNegate>(rows + i * ld, rhs + i * rhs_ld, descendants, j,
                                       kNegate ? -inv_d : inv_d);
    }
    for (int i = 0; i < n; ++i) {  // L·x = z
      for (int hi = parent[i], lo; hi >= 0; hi = parent[lo]) {
        lo = run_start[hi];
        const detail::RowRun ancestors{rows + lo * ld, ld, h + lo * hld + i, hld, hi - lo + 1};
        detail::combineBlock<P, false>(rows + i * ld, rows + i * ld, ancestors, j, 1.0);
      }
    }
  });
}

}  // namespace

QUADMPC_SIMD_CLONES
void solveMassMatrixRows(const Model& model, const Data& data, Eigen::Ref<RowMatrixX> x) {
  massSolveRows<false>(model, data, x.data(), x.outerStride(), x.data(), x.outerStride(), x.cols());
}

QUADMPC_SIMD_CLONES
void detail::solveMassMatrixRowsNegated(const Model& model, const Data& data,
                                        const Eigen::Ref<const RowMatrixX>& rhs,
                                        Eigen::Ref<RowMatrixX> x) {
  massSolveRows<true>(model, data, rhs.data(), rhs.outerStride(), x.data(), x.outerStride(),
                      x.cols());
}

const MatrixX& computeMinverse(const Model& model, Data& data) {
  data.Minv.setIdentity();
  solveMassMatrix(model, data, data.Minv);
  return data.Minv;
}

}  // namespace quadmpc::dynamics
