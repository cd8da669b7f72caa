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

// Columns [j, j + 4·P) of y ← (y0 ∓ Σ a_k·x_k)·scale. y0 may be y; nothing is stored before
// every source is read.
template <int P, bool kAdd>
QUADMPC_INLINE void accumulatePacks(Pack (&acc)[P], double a, const double* x) {
  const Pack ak = {a, a, a, a};
  for (int p = 0; p < P; ++p) {
    const Pack xk = *reinterpret_cast<const PackU*>(x + 4 * p);
    if constexpr (kAdd) {
      acc[p] += ak * xk;
    } else {
      acc[p] -= ak * xk;
    }
  }
}

// Columns [j, j + 4·P) of y ← (y0 ∓ Σ a_k·x_k)·scale. y0 may be y; nothing is stored before
// every source is read. Sources go two at a time, which halves the loop's bookkeeping per
// source (the second is addressed off the first); the order of the sums is unchanged.
template <int P, bool kAdd>
QUADMPC_INLINE void combinePacks(double* y, const double* y0, const RowRun& s, Eigen::Index j,
                                 double scale) {
  Pack acc[P];
  for (int p = 0; p < P; ++p) acc[p] = *reinterpret_cast<const PackU*>(y0 + j + 4 * p);
  const double* __restrict x = s.x + j;
  const double* a = s.a;
  const Eigen::Index xs = s.x_stride, as = s.a_stride;
  int k = 0;
  for (; k + 2 <= s.count; k += 2, x += 2 * xs, a += 2 * as) {
    accumulatePacks<P, kAdd>(acc, a[0], x);
    accumulatePacks<P, kAdd>(acc, a[as], x + xs);
  }
  if (k < s.count) accumulatePacks<P, kAdd>(acc, a[0], x);
  const Pack sc = {scale, scale, scale, scale};
  for (int p = 0; p < P; ++p) *reinterpret_cast<PackU*>(y + j + 4 * p) = acc[p] * sc;
}

// Column j alone of y ← (y0 ∓ Σ a_k·x_k)·scale.
template <bool kAdd>
QUADMPC_INLINE void combineColumn(double* y, const double* y0, const RowRun& s, Eigen::Index j,
                                  double scale) {
  double acc = y0[j];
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

// One block of a sweep: columns [j, j + 4·P), or column j alone for P = 0.
template <int P, bool kAdd>
QUADMPC_INLINE void combineBlock(double* y, const double* y0, const RowRun& s, Eigen::Index j,
                                 double scale) {
  if constexpr (P == 0) {
    combineColumn<kAdd>(y, y0, s, j, scale);
  } else {
    combinePacks<P, kAdd>(y, y0, s, j, scale);
  }
}

// The column blocks rows of n doubles are swept in, body.template operator()<P>(j) for each:
// thirty-six columns (P = 9) while they last where nine packs fit in registers
// (nineAccumulatorPacksFit: the AVX2 clones), then twenty-four (P = 6), one block of four to
// twenty, then single columns (P = 0). Six packs are twelve of the baseline build's sixteen
// SSE2 registers. With AVX2 a row of 2·nv = 36 is one block: one pass over the rows, and per
// source one broadcast and one loop step instead of two, which took 13 % off the derivative
// solve (measured; splitting the sums of narrow blocks in two, against FMA latency, did not
// help). Algorithms that sweep many rows of the same width put this loop outside theirs, so
// that their sweeps see a block width known at compile time: the per-sweep bookkeeping is
// then a few instructions, not a dispatch over widths.
template <class Body>
QUADMPC_INLINE void forEachColumnBlock(Eigen::Index n, Body&& body) {
  Eigen::Index j = 0;
  if (nineAccumulatorPacksFit()) {
    for (; j + 36 <= n; j += 36) body.template operator()<9>(j);
  }
  for (; j + 24 <= n; j += 24) body.template operator()<6>(j);
  switch ((n - j) / 4) {
    case 5:
      body.template operator()<5>(j);
      j += 20;
      break;
    case 4:
      body.template operator()<4>(j);
      j += 16;
      break;
    case 3:
      body.template operator()<3>(j);
      j += 12;
      break;
    case 2:
      body.template operator()<2>(j);
      j += 8;
      break;
    case 1:
      body.template operator()<1>(j);
      j += 4;
      break;
    default:
      break;
  }
  for (; j < n; ++j) body.template operator()<0>(j);
}

// y[0, n) ← (y0 - Σ a_k·x_k)·scale (kAdd: y0 + Σ), out of place: y0 is the target's starting
// value (it may be y itself). No source may overlap y.
template <bool kAdd = false>
QUADMPC_INLINE void combineRowsFrom(double* y, const double* y0, const RowRun& s, Eigen::Index n,
                                    double scale = 1.0) {
  forEachColumnBlock(n, [&]<int P>(Eigen::Index j)
                            QUADMPC_INLINE_LAMBDA { combineBlock<P, kAdd>(y, y0, s, j, scale); });
}

// y[0, n) ← (y - Σ a_k·x_k)·scale (kAdd: y + Σ), in place. No source may overlap y.
template <bool kAdd = false>
QUADMPC_INLINE void combineRows(double* y, const RowRun& s, Eigen::Index n, double scale = 1.0) {
  combineRowsFrom<kAdd>(y, y, s, n, scale);
}

// A = L·Lᵀ in place: L into A's lower triangle (the strict upper one is left as it was). False
// when A is not positive definite (a pivot ≤ 0), as Eigen's LLT reports it.
bool choleskyFactorize(ContactMatrix& A);

// Y ← (L·Lᵀ)⁻¹·Y where L is the lower triangle of the packed Cholesky factor LLT.
void choleskySolveRows(const ContactMatrix& LLT, Eigen::Ref<RowMatrixX> Y);

// Z ← Z + A·Y for a row-major A (Z.rows() x Y.rows()); Y must not overlap Z.
void addProductRows(const Eigen::Ref<const RowMatrixX>& A, const Eigen::Ref<const RowMatrixX>& Y,
                    Eigen::Ref<RowMatrixX> Z);

}  // namespace quadmpc::dynamics::detail
