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

namespace quadmpc::solver::detail {

// Blocks of target columns: neighbouring columns that take the same term columns xₗ (with their
// own coefficients) swept together. Each pack of xₗ, once loaded, feeds one accumulator per
// target column, so a block of K columns shares the loads of x and the loop's bookkeeping that
// K separate sweeps would each repeat, and it has K times as many independent multiply-add
// chains in flight (a single column's chains, one per pack, are latency-bound).

// The target columns of a block sweep: column k at y + k·ld, which keeps its rows from
// first + k·stagger to the end. stagger = 1 is a block across a lower triangle's diagonal: each
// column starts one row below the previous one, and the rows above belong to the strict upper
// triangle, which is computed (the block shares the packs) but never stored.
// An addend (column k at addend + k·addend_ld, all rows readable) is added to the kept rows on
// the way, saving a pass over y.
struct TargetColumns {
  double* y;
  Index ld;
  Index first;
  Index stagger;
  const double* addend = nullptr;
  Index addend_ld = 0;
};

// Two target columns of at most three packs each: twelve accumulators in the baseline build (a
// pack is two SSE2 registers there), plus two broadcast coefficients and one product, so the
// block fits the sixteen vector registers of both builds.
inline constexpr int kBlockPacks = 3;

// Stores the P packs of one column of the block from row i, the rows before `kept` left as
// they were (only the first packs can reach back before it).
template <int P>
QUADMPC_SOLVER_INLINE void storeKeptRows(double* __restrict y, const Pack* acc, Index i,
                                         Index kept) {
  for (int p = 0; p < P; ++p) {
    const Index row = i + 4 * p;
    if (row >= kept) {
      *reinterpret_cast<PackU*>(y + row) = acc[p];
    } else {
      // Lane by lane over all four (not from kept − row on), which GCC would make a memcpy call.
      for (int lane = 0; lane < 4; ++lane) {
        if (row + lane >= kept) y[row + lane] = acc[p][lane];
      }
    }
  }
}

// acc[k][p] += b[k·b_step]·x[4·p…]: one term of a block, each loaded pack of x feeding the K
// columns.
template <int K, int P>
QUADMPC_SOLVER_INLINE void addBlockTerm(Pack (*acc)[P], const double* __restrict x, const double* b,
                                        Index b_step) {
  double s[K];
  for (int k = 0; k < K; ++k) s[k] = b[k * b_step];
  for (int p = 0; p < P; ++p) {
    const Pack xp = *reinterpret_cast<const PackU*>(x + 4 * p);
    for (int k = 0; k < K; ++k) acc[k][p] += s[k] * xp;
  }
}

// Rows [i, i + 4·P) of the K columns of a block, column k taking the coefficients
// t.b + k·b_step (the terms' x are shared) and starting from y (+ the addend, if any).
template <int K, int P>
QUADMPC_SOLVER_INLINE void sweepBlockPacks(const TargetColumns& y, const Terms& t, Index b_step,
                                           Index i) {
  Pack acc[K][P];
  for (int k = 0; k < K; ++k) {
    for (int p = 0; p < P; ++p) {
      acc[k][p] = *reinterpret_cast<const PackU*>(y.y + k * y.ld + i + 4 * p);
      if (y.addend)
        acc[k][p] += *reinterpret_cast<const PackU*>(y.addend + k * y.addend_ld + i + 4 * p);
    }
  }
  // Two terms an iteration: the loop's bookkeeping (pointer steps, count, branch) is otherwise
  // a third of its instructions at two columns of three packs.
  const double* x = t.x + i;
  const double* b = t.b;
  Index l = 0;
  for (; l + 2 <= t.count; l += 2, x += 2 * t.x_stride, b += 2 * t.b_stride) {
    addBlockTerm<K, P>(acc, x, b, b_step);
    addBlockTerm<K, P>(acc, x + t.x_stride, b + t.b_stride, b_step);
  }
  if (l < t.count) addBlockTerm<K, P>(acc, x, b, b_step);
  for (int k = 0; k < K; ++k) storeKeptRows<P>(y.y + k * y.ld, acc[k], i, y.first + k * y.stagger);
}

// Rows [i, end) of one block, end − i a multiple of four.
template <int K>
QUADMPC_SOLVER_INLINE void sweepBlockWholePacks(const TargetColumns& y, const Terms& t,
                                                Index b_step, Index i, Index end) {
  for (; i + 4 * kBlockPacks <= end; i += 4 * kBlockPacks) {
    sweepBlockPacks<K, kBlockPacks>(y, t, b_step, i);
  }
  switch ((end - i) / 4) {
    case 2:
      sweepBlockPacks<K, 2>(y, t, b_step, i);
      break;
    case 1:
      sweepBlockPacks<K, 1>(y, t, b_step, i);
      break;
    default:
      break;
  }
}

// y(:, k) ← y(:, k) + Σₗ t.b[l·t.b_stride + k·b_step]·xₗ for the K columns of a block, on the
// rows each keeps (y.first + k·y.stagger to end). As in sweep, the packs are laid out from the
// end so that only the first one reaches back before y.first, into rows that are read but not
// written; a column too short for that ends in scalar rows instead.
template <int K>
QUADMPC_SOLVER_INLINE void sweepBlock(const TargetColumns& y, const Terms& t, Index b_step,
                                      Index end) {
  const Index n = end - y.first;
  if (n <= 0) return;
  const Index head = end - 4 * ((n + 3) / 4);
  if (head >= 0) {
    sweepBlockWholePacks<K>(y, t, b_step, head, end);
    return;
  }
  const Index whole = y.first + 4 * (n / 4);
  sweepBlockWholePacks<K>(y, t, b_step, y.first, whole);
  for (Index i = whole; i < end; ++i) {
    double acc[K];
    for (int k = 0; k < K; ++k) {
      acc[k] = y.y[k * y.ld + i] + (y.addend ? y.addend[k * y.addend_ld + i] : 0.0);
    }
    const double* x = t.x + i;
    const double* b = t.b;
    for (Index l = 0; l < t.count; ++l, x += t.x_stride, b += t.b_stride) {
      for (int k = 0; k < K; ++k) acc[k] += b[k * b_step] * *x;
    }
    for (int k = 0; k < K; ++k) {
      if (i >= y.first + k * y.stagger) y.y[k * y.ld + i] = acc[k];
    }
  }
}

}  // namespace quadmpc::solver::detail
