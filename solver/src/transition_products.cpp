#include "quadmpc/solver/transition_products.hpp"

#include <algorithm>
#include <type_traits>

#include "column_sweeps.hpp"

namespace quadmpc::solver {
namespace {

// Target columns formed together by one block sweep (column_sweeps.hpp): two, as many as the
// vector registers hold accumulators for at three packs a column (kBlockPacks).
constexpr int kColumnBlock = 2;

}  // namespace

TransitionProducts::TransitionProducts(int ndx, int nu_max) : ndx_(ndx), nv_(ndx / 2) {
  const int m = ndx + nu_max;
  VJd_ = Eigen::MatrixXd::Zero(ndx, nv_);
  P_ = Eigen::MatrixXd::Zero(ndx, nv_);
  Y_ = Eigen::MatrixXd::Zero(ndx, m);
  Gt_ = Eigen::MatrixXd::Zero(ndx, nv_);
  g_ = Eigen::VectorXd::Zero(ndx);
  R_ = Eigen::MatrixXd::Zero(nv_, kColumnBlock);
  W_ = Eigen::MatrixXd::Zero(ndx, kColumnBlock);
  z_ = Eigen::VectorXd::Zero(nv_);
}

namespace {

using detail::Index;
using detail::sweep;
using detail::sweepBlock;
using detail::TargetColumns;
using detail::Terms;

// Column-major operand: element (i, j) at data[j·ld + i].
template <typename Scalar>
struct View {
  Scalar* data;
  Index ld;
  Scalar* col(Index j) const { return data + j * ld; }
  Scalar& operator()(Index i, Index j) const { return data[j * ld + i]; }
};

template <typename Matrix>
auto view(Matrix& A) {
  return View<std::remove_reference_t<decltype(*A.data())>>{A.data(), A.outerStride()};
}

struct Operands {
  Index ndx, nv, nb, nu;
  double c, hq, hv;
  View<const double> V, Bx, Bd;  // Bx, Bδ: the leading nb × nb blocks of Jx, Jδ
  // Axᵀ (ndx × nv) and Auᵀ (nu × nv): the row-major Ax, Au read as column-major transposes, so
  // a column of Mᵀ is contiguous (what the Mᵀ·R sweeps stream) and a column of M is a row of it.
  View<const double> AxT, AuT;
  const double* vx;
  View<double> VJd, P, Y, Gt, Qxx, Qxu, Quu;
  View<double> R;  // a block's columns of Hᵀ·Jδᵀ·Y, then Hᵀ·Jδᵀ·V'x (nv × kColumnBlock)
  View<double> W;  // a block's columns of Jxᵀ·Y + Nᵀ·Jδᵀ·Y (ndx × kColumnBlock)
  double* g;       // Gt·Y(:nb, j) (2·nb)
  double* z;       // (Jδᵀ·V'x)_q (nv)
  double* qx;
  double* qu;
};

// Notation of TransitionFactors: Jx = blkdiag(Bx, I), Jδ = blkdiag(Bδ, I) with nb × nb blocks,
// N = [0 c·I; 0 0] (ndx × ndx), H = [hq·I; hv·I] (ndx × nv), subscripts q and v for the first and
// second halves of the rows or columns. A product with Jx, Jδ, N or H is a scaled sum of halves
// plus a correction of nb rows or columns, so each is folded into the sweep that forms a column.

// out[i] = a·x[i] + b·z[i], i < n: the halves' scaled sums the factors reduce to. A helper
// rather than a loop in place so that the restrict lets the compiler vectorize it.
QUADMPC_SOLVER_INLINE void scaledSum(double* __restrict out, double a, const double* x, double b,
                                     const double* z, Index n) {
  for (Index i = 0; i < n; ++i) out[i] = a * x[i] + b * z[i];
}

QUADMPC_SOLVER_INLINE void copy(double* __restrict out, const double* x, Index n) {
  for (Index i = 0; i < n; ++i) out[i] = x[i];
}

// Y(:, j) before the P·M term: (V'·[Jx 0] + (V'·Jδ)·[N 0])(:, j). Columns j < nb were formed
// with V'·Jδ, before the blocks.
QUADMPC_SOLVER_INLINE void startY(const Operands& o, Index j) {
  const Index ndx = o.ndx, nv = o.nv;
  double* y = o.Y.col(j);
  if (j >= o.nb && j < nv) {
    copy(y, o.V.col(j), ndx);
  } else if (j >= nv && j < ndx) {
    const double* d = j - nv < o.nb ? o.VJd.col(j - nv) : o.V.col(j - nv);
    scaledSum(y, 1.0, o.V.col(j), o.c, d, ndx);
  } else if (j >= ndx) {
    for (Index i = 0; i < ndx; ++i) y[i] = 0.0;
  }
}

// From a finished column y of Y: r = Hᵀ·(Jδᵀ·y), where (Jδᵀ·y)_q differs from y_q in its first
// nb rows, and w = Jxᵀ·y + Nᵀ·Jδᵀ·y; both take [Bδᵀ; Bxᵀ]·y(:nb), formed first in one sweep.
QUADMPC_SOLVER_INLINE void formRW(const Operands& o, const double* y, double* r, double* w) {
  const Index nv = o.nv, nb = o.nb;
  const double c = o.c, hq = o.hq, hv = o.hv;
  double* g = o.g;
  for (Index i = 0; i < 2 * nb; ++i) g[i] = 0.0;
  sweep(g, Terms{o.Gt.data, o.Gt.ld, y, 1, nb}, 0, 2 * nb);
  for (Index a = 0; a < nb; ++a) {
    r[a] = hq * g[a] + hv * y[nv + a];
    w[a] = g[nb + a];
    w[nv + a] = y[nv + a] + c * g[a];
  }
  scaledSum(r + nb, hq, y + nb, hv, y + nv + nb, nv - nb);
  copy(w + nb, y + nb, nv - nb);
  scaledSum(w + nv + nb, 1.0, y + nv + nb, c, y + nb, nv - nb);
}

// Target columns [j, j + K) of Q, all on the same side of the x/u boundary, formed together: one
// block sweep for the K columns of Y = V'·[Fx Fu], then one for the K columns of Q, so each pack
// of P (in Y) and of Mᵀ (in Q) loaded feeds K columns.
template <int K>
QUADMPC_SOLVER_INLINE void accumulateBlock(const Operands& o, Index j) {
  const Index ndx = o.ndx, nv = o.nv;
  const bool x_block = j < ndx;

  // Y(:, j + k) = (V'·[Jx 0] + (V'·Jδ)·[N 0] + P·M)(:, j + k), M(:, j + k) a row of AxT or AuT.
  for (int k = 0; k < K; ++k) startY(o, j + k);
  const Terms pm = x_block ? Terms{o.P.data, o.P.ld, o.AxT.data + j, o.AxT.ld, nv}
                           : Terms{o.P.data, o.P.ld, o.AuT.data + (j - ndx), o.AuT.ld, nv};
  sweepBlock<K>(TargetColumns{o.Y.col(j), o.Y.ld, 0, 0}, pm, 1, ndx);

  for (int k = 0; k < K; ++k) formRW(o, o.Y.col(j + k), o.R.col(k), o.W.col(k));

  // Q(:, j + k) += w + (Mᵀ·R)(:, j + k) on the rows kept: Qxx's lower triangle, all of Qxu (the
  // column-major form the gains solve reads) and Quu's lower triangle.
  const Terms mr{o.AxT.data, o.AxT.ld, o.R.data, 1, nv};
  if (x_block) {
    sweepBlock<K>(TargetColumns{o.Qxx.col(j), o.Qxx.ld, j, 1, o.W.data, o.W.ld}, mr, o.R.ld, ndx);
  } else {
    const Index a = j - ndx;
    sweepBlock<K>(TargetColumns{o.Qxu.col(a), o.Qxu.ld, 0, 0, o.W.data, o.W.ld}, mr, o.R.ld, ndx);
    sweepBlock<K>(TargetColumns{o.Quu.col(a), o.Quu.ld, a, 1},
                  Terms{o.AuT.data, o.AuT.ld, o.R.data, 1, nv}, o.R.ld, o.nu);
  }
}

// Q += [Fx Fu]ᵀ·V'·[Fx Fu] and q += [Fx Fu]ᵀ·V'x from the factors (notation above): the
// set-up shared by all columns, then the target columns block by block.
QUADMPC_SOLVER_CLONES
void sweepTargetColumns(const Operands& o, Index first, Index end, bool gradient) {
  const Index ndx = o.ndx, nv = o.nv, nb = o.nb;
  const double c = o.c, hq = o.hq, hv = o.hv;

  // V'·Jδ and V'·Jx differ from V' in their first nb columns only: V'(:, :nb)·Bδ and ·Bx (the
  // latter is already Y's first nb columns before the P·M term).
  for (Index j = 0; j < nb; ++j) {
    double* vjd = o.VJd.col(j);
    double* y = o.Y.col(j);
    for (Index i = 0; i < ndx; ++i) vjd[i] = y[i] = 0.0;
    sweep(vjd, Terms{o.V.data, o.V.ld, o.Bd.col(j), 1, nb}, 0, ndx);
    sweep(y, Terms{o.V.data, o.V.ld, o.Bx.col(j), 1, nb}, 0, ndx);
  }
  // P = V'·Jδ·H = hq·(V'·Jδ)_q + hv·V'_v.
  for (Index j = 0; j < nv; ++j) {
    scaledSum(o.P.col(j), hq, j < nb ? o.VJd.col(j) : o.V.col(j), hv, o.V.col(nv + j), ndx);
  }

  // Gt = [Bδᵀ; Bxᵀ] (2·nb × nb): the corrections of the first nb rows of Jδᵀ·Y and Jxᵀ·Y.
  for (Index l = 0; l < nb; ++l) {
    for (Index a = 0; a < nb; ++a) {
      o.Gt(a, l) = o.Bd(l, a);
      o.Gt(nb + a, l) = o.Bx(l, a);
    }
  }

  // Blocks of kColumnBlock columns; they do not straddle the x/u boundary (ndx is even, so only
  // an odd nu leaves a single column).
  for (Index j = first; j < end;) {
    const Index side_end = j < ndx ? std::min(ndx, end) : end;
    if (side_end - j >= kColumnBlock) {
      accumulateBlock<kColumnBlock>(o, j);
      j += kColumnBlock;
    } else {
      accumulateBlock<1>(o, j);
      j += 1;
    }
  }

  if (!gradient) return;
  // The same factors for the gradient: q += [Fx Fu]ᵀ·V'x.
  const double* vx = o.vx;
  double* q = o.qx;
  double* r = o.R.data;  // Hᵀ·Jδᵀ·V'x
  for (Index a = 0; a < nb; ++a) {
    const double* bd = o.Bd.col(a);
    const double* bx = o.Bx.col(a);
    double td = 0.0, tx = 0.0;
    for (Index l = 0; l < nb; ++l) {
      td += bd[l] * vx[l];
      tx += bx[l] * vx[l];
    }
    o.z[a] = td;
    q[a] += tx;
  }
  for (Index i = nb; i < nv; ++i) o.z[i] = vx[i];
  for (Index i = nb; i < ndx; ++i) q[i] += vx[i];
  for (Index i = 0; i < nv; ++i) {
    q[nv + i] += c * o.z[i];
    r[i] = hq * o.z[i] + hv * vx[nv + i];
  }
  sweep(q, Terms{o.AxT.data, o.AxT.ld, r, 1, nv}, 0, ndx);
  sweep(o.qu, Terms{o.AuT.data, o.AuT.ld, r, 1, nv}, 0, o.nu);
}

}  // namespace

void TransitionProducts::accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                                    const Eigen::VectorXd& Vx, QBlocks Q) {
  accumulateColumns(f, Vxx, Vx, Q, 0, ndx_ + f.Au->cols(), true);
}

void TransitionProducts::accumulateColumns(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                                           const Eigen::VectorXd& Vx, QBlocks Q, Eigen::Index first,
                                           Eigen::Index end, bool gradient) {
  const Operands o{ndx_,
                   nv_,
                   f.nb,
                   f.Au->cols(),
                   f.c,
                   f.hq,
                   f.hv,
                   view(Vxx),
                   view(*f.Jx),
                   view(*f.Jdx),
                   View<const double>{f.Ax->data(), f.Ax->outerStride()},
                   View<const double>{f.Au->data(), f.Au->outerStride()},
                   Vx.data(),
                   view(VJd_),
                   view(P_),
                   view(Y_),
                   view(Gt_),
                   view(Q.xx),
                   view(Q.xu),
                   view(Q.uu),
                   view(R_),
                   view(W_),
                   g_.data(),
                   z_.data(),
                   Q.x.data(),
                   Q.u.data()};
  sweepTargetColumns(o, first, end, gradient);
}

}  // namespace quadmpc::solver
