#pragma once
// Small dense kernels on row-major right-hand sides (internal to dynamics/). The derivative
// solves combine rows of 2·nv (or fewer) contiguous doubles. Each target row is finished in one
// sweep, y ← (y ∓ Σ a_k·x_k)·scale, with a block of columns held in registers while the sources
// stream past: the target is loaded and stored once instead of once per source, which is what
// bounds the plain axpy formulation at these sizes. The sources of one sweep are evenly spaced
// rows (a contiguous run of a row-major matrix) with evenly spaced coefficients (a row or a
// column of a matrix), so a sweep needs no gathered lists. The kernels are inlined into
// QUADMPC_SIMD_CLONES functions (simd_clones.hpp), so they are built for both targets.
#include "quadmpc/dynamics/data.hpp"
#include "simd_clones.hpp"

namespace quadmpc::dynamics::detail {

// Four doubles as one value (a GNU vector): one AVX register in the x86-64-v3 clones, two SSE2
// halves in the baseline. Spelled out because left to itself the vectorizer runs across the
// sources (gathers) instead of along the row. PackU is the same at any double's alignment.
using Pack = double __attribute__((vector_size(4 * sizeof(double))));
using PackU = double __attribute__((vector_size(4 * sizeof(double)), aligned(alignof(double))));

// The sources of one sweep: count rows x + k·x_stride with coefficients a[k·a_stride].
struct RowRun {
  const double* x;
  Eigen::Index x_stride;
  const double* a;
  Eigen::Index a_stride;
  int count;
};

// Columns [j, j + 4·P) of y ← (y ∓ Σ a_k·x_k)·scale.
template <int P, bool kAdd>
QUADMPC_INLINE void combinePacks(double* __restrict y, const RowRun& s, Eigen::Index j,
                                 double scale) {
  Pack acc[P];
  for (int p = 0; p < P; ++p) acc[p] = *reinterpret_cast<const PackU*>(y + j + 4 * p);
  const double* __restrict x = s.x + j;
  const double* a = s.a;
  for (int k = 0; k < s.count; ++k, x += s.x_stride, a += s.a_stride) {
    const double a0 = *a;
    const Pack ak = {a0, a0, a0, a0};
    for (int p = 0; p < P; ++p) {
      const Pack xk = *reinterpret_cast<const PackU*>(x + 4 * p);
      if constexpr (kAdd) {
        acc[p] += ak * xk;
      } else {
        acc[p] -= ak * xk;
      }
    }
  }
  const Pack sc = {scale, scale, scale, scale};
  for (int p = 0; p < P; ++p) *reinterpret_cast<PackU*>(y + j + 4 * p) = acc[p] * sc;
}

// y[0, n) ← (y - Σ a_k·x_k)·scale (kAdd: y + Σ). No source may overlap y.
template <bool kAdd = false>
QUADMPC_INLINE void combineRows(double* __restrict y, const RowRun& s, Eigen::Index n,
                                double scale = 1.0) {
  // Sixteen columns at most per sweep: four accumulators are eight SSE2 registers in the
  // baseline build, which has sixteen; more would spill there. The rest of a row goes in one
  // sweep of up to twelve columns, then one by one.
  Eigen::Index j = 0;
  for (; j + 16 <= n; j += 16) combinePacks<4, kAdd>(y, s, j, scale);
  switch ((n - j) / 4) {
    case 3:
      combinePacks<3, kAdd>(y, s, j, scale);
      j += 12;
      break;
    case 2:
      combinePacks<2, kAdd>(y, s, j, scale);
      j += 8;
      break;
    case 1:
      combinePacks<1, kAdd>(y, s, j, scale);
      j += 4;
      break;
    default:
      break;
  }
  for (; j < n; ++j) {
    double acc = y[j];
    const double* x = s.x + j;
    const double* a = s.a;
    for (int k = 0; k < s.count; ++k, x += s.x_stride, a += s.a_stride) {
      if constexpr (kAdd) {
        acc += *a * *x;
      } else {
        acc -= *a * *x;
      }
    }
    y[j] = acc * scale;
  }
}

// The dof_parent walk from a dof to the root, in runs of consecutive dofs [lo, hi] (a
// quadruped's foot has two: its leg, then the base):
//   for (int hi = last, lo; hi >= 0; hi = parent[lo]) { lo = runStart(parent, hi); ... }
QUADMPC_INLINE int runStart(const int* parent, int hi) {
  int lo = hi;
  while (lo > 0 && parent[lo] == lo - 1) --lo;
  return lo;
}

// Y ← (L·Lᵀ)⁻¹·Y where L is the lower triangle of the packed Cholesky factor LLT.
void choleskySolveRows(const ContactMatrix& LLT, Eigen::Ref<RowMatrixX> Y);

// Z ← Z - A·Y for a row-major A (Z.rows() x Y.rows()); Y must not overlap Z.
void subtractProductRows(const Eigen::Ref<const RowMatrixX>& A,
                         const Eigen::Ref<const RowMatrixX>& Y, Eigen::Ref<RowMatrixX> Z);

}  // namespace quadmpc::dynamics::detail
