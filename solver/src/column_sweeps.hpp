#pragma once
// Column sweeps, the building block of the solver's dense kernels (internal to solver/src):
// y ← (y ± Σₗ bₗ·xₗ)·scale down one contiguous column y, the xₗ being columns of a
// column-major matrix. A block of y stays in registers while the terms stream past, so y is
// loaded and stored once rather than once per term, which is what bounds a plain axpy
// formulation at these sizes. Forced inline: they are meant to be inlined into
// QUADMPC_SOLVER_CLONES functions (simd_clones.hpp), which builds them for both targets.
#include <Eigen/Core>

#include "simd_clones.hpp"

namespace quadmpc::solver::detail {

using Index = Eigen::Index;

// Four doubles as one value (a GNU vector): one AVX register in the v3 clone, two SSE2 halves in
// the baseline. Written out because the vectorizer, left alone, vectorizes across the sum's terms
// (strided gathers) instead of down the column. PackU loads and stores at any double's alignment.
using Pack = double __attribute__((vector_size(4 * sizeof(double))));
using PackU = double __attribute__((vector_size(4 * sizeof(double)), aligned(alignof(double))));

// The terms of one column sweep: y ← (y ± Σₗ b[l·b_stride]·x[l·x_stride])·scale, the x being
// columns (x_stride apart) and the b evenly spaced coefficients (a column or a row).
struct Terms {
  const double* x;
  Index x_stride;
  const double* b;
  Index b_stride;
  Index count;
};

// Rows [i, i + 4·P) of one sweep, the P packs of the target kept in registers while the terms
// stream past: the target is loaded and stored once rather than once per term. With kMasked the
// first pack's rows before `first` are computed but not stored (the head of a column segment that
// does not start on a pack boundary). No helper takes or returns a Pack by value: GCC warns
// about that ABI in the baseline build.
template <int P, bool kSubtract, bool kMasked = false>
QUADMPC_SOLVER_INLINE void sweepPacks(double* __restrict y, const Terms& t, Index i, double scale,
                                      Index first = 0) {
  Pack acc[P];
  for (int p = 0; p < P; ++p) acc[p] = *reinterpret_cast<const PackU*>(y + i + 4 * p);
  const double* __restrict x = t.x + i;
  const double* b = t.b;
  for (Index l = 0; l < t.count; ++l, x += t.x_stride, b += t.b_stride) {
    const double s = *b;
    for (int p = 0; p < P; ++p) {
      if constexpr (kSubtract) {
        acc[p] -= s * *reinterpret_cast<const PackU*>(x + 4 * p);
      } else {
        acc[p] += s * *reinterpret_cast<const PackU*>(x + 4 * p);
      }
    }
  }
  int p = 0;
  if constexpr (kMasked) {
    for (int lane = static_cast<int>(first - i); lane < 4; ++lane)
      y[i + lane] = acc[0][lane] * scale;
    p = 1;
  }
  for (; p < P; ++p) *reinterpret_cast<PackU*>(y + i + 4 * p) = acc[p] * scale;
}

// Rows [i, end) of one sweep with end − i a multiple of four, sixteen rows at most at a time:
// four packs are eight SSE2 registers in the baseline build, which has sixteen, so nothing
// spills there.
template <bool kSubtract>
QUADMPC_SOLVER_INLINE void sweepWholePacks(double* __restrict y, const Terms& t, Index i, Index end,
                                           double scale) {
  for (; i + 16 <= end; i += 16) sweepPacks<4, kSubtract>(y, t, i, scale);
  switch ((end - i) / 4) {
    case 3:
      sweepPacks<3, kSubtract>(y, t, i, scale);
      break;
    case 2:
      sweepPacks<2, kSubtract>(y, t, i, scale);
      break;
    case 1:
      sweepPacks<1, kSubtract>(y, t, i, scale);
      break;
    default:
      break;
  }
}

// Rows [begin, end) of y, a column (y[i] is row i, and so is t.x[i] in each term's column).
// When the rows do not fill whole packs, the first pack starts before `begin` (rows that are read
// but not written) if the column has rows there, so no row is left to scalar code.
template <bool kSubtract = false>
QUADMPC_SOLVER_INLINE void sweep(double* __restrict y, const Terms& t, Index begin, Index end,
                                 double scale = 1.0) {
  const Index n = end - begin;
  if (n <= 0) return;
  const Index head = end - 4 * ((n + 3) / 4);
  if (head == begin) {
    sweepWholePacks<kSubtract>(y, t, begin, end, scale);
  } else if (head >= 0) {
    sweepPacks<1, kSubtract, true>(y, t, head, scale, begin);
    sweepWholePacks<kSubtract>(y, t, head + 4, end, scale);
  } else {
    const Index whole = begin + 4 * (n / 4);
    sweepWholePacks<kSubtract>(y, t, begin, whole, scale);
    for (Index i = whole; i < end; ++i) {
      double acc = y[i];
      const double* x = t.x + i;
      const double* b = t.b;
      for (Index l = 0; l < t.count; ++l, x += t.x_stride, b += t.b_stride) {
        if constexpr (kSubtract) {
          acc -= *b * *x;
        } else {
          acc += *b * *x;
        }
      }
      y[i] = acc * scale;
    }
  }
}

}  // namespace quadmpc::solver::detail
