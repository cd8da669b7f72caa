#include "quadmpc/solver/transition_products.hpp"

#include <type_traits>

#include "column_sweeps.hpp"

namespace quadmpc::solver {

TransitionProducts::TransitionProducts(int ndx, int nu_max) : ndx_(ndx), nv_(ndx / 2) {
  const int m = ndx + nu_max;
  VJd_ = Eigen::MatrixXd::Zero(ndx, nv_);
  P_ = Eigen::MatrixXd::Zero(ndx, nv_);
  Y_ = Eigen::MatrixXd::Zero(ndx, m);
  Gt_ = Eigen::MatrixXd::Zero(ndx, nv_);
  g_ = Eigen::VectorXd::Zero(ndx);
  r_ = Eigen::VectorXd::Zero(nv_);
  w_ = Eigen::VectorXd::Zero(ndx);
  z_ = Eigen::VectorXd::Zero(nv_);
}

namespace {

using detail::Index;
using detail::sweep;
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
  double* g;  // Gt·Y(:nb, j) (2·nb)
  double* r;  // one column of R = Hᵀ·Jδᵀ·Y, then Hᵀ·Jδᵀ·V'x (nv)
  double* w;  // one column of Jxᵀ·Y + Nᵀ·Jδᵀ·Y (ndx)
  double* z;  // (Jδᵀ·V'x)_q (nv)
  double* qx;
  double* qu;
};

// Notation of TransitionFactors: Jx = blkdiag(Bx, I), Jδ = blkdiag(Bδ, I) with nb × nb blocks,
// N = [0 c·I; 0 0] (ndx × ndx), H = [hq·I; hv·I] (ndx × nv), subscripts q and v for the first and
// second halves of the rows or columns. A product with Jx, Jδ, N or H is a scaled sum of halves
// plus a correction of nb rows or columns, so each is folded into the sweep that forms a column.
QUADMPC_SOLVER_CLONES
void accumulateColumns(const Operands& o) {
  const Index ndx = o.ndx, nv = o.nv, nb = o.nb, m = o.ndx + o.nu;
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
    const double* a = j < nb ? o.VJd.col(j) : o.V.col(j);
    const double* b = o.V.col(nv + j);
    double* p = o.P.col(j);
    for (Index i = 0; i < ndx; ++i) p[i] = hq * a[i] + hv * b[i];
  }

  // Gt = [Bδᵀ; Bxᵀ] (2·nb × nb): the corrections of the first nb rows of Jδᵀ·Y and Jxᵀ·Y.
  for (Index l = 0; l < nb; ++l) {
    for (Index a = 0; a < nb; ++a) {
      o.Gt(a, l) = o.Bd(l, a);
      o.Gt(nb + a, l) = o.Bx(l, a);
    }
  }

  for (Index j = 0; j < m; ++j) {
    // Y(:, j) = (V'·[Jx 0] + (V'·Jδ)·[N 0] + P·M)(:, j).
    double* y = o.Y.col(j);
    if (j >= nb && j < nv) {
      const double* v = o.V.col(j);
      for (Index i = 0; i < ndx; ++i) y[i] = v[i];
    } else if (j >= nv && j < ndx) {
      const double* v = o.V.col(j);
      const double* d = j - nv < nb ? o.VJd.col(j - nv) : o.V.col(j - nv);
      for (Index i = 0; i < ndx; ++i) y[i] = v[i] + c * d[i];
    } else if (j >= ndx) {
      for (Index i = 0; i < ndx; ++i) y[i] = 0.0;
    }
    const Terms pm = j < ndx ? Terms{o.P.data, o.P.ld, o.AxT.data + j, o.AxT.ld, nv}
                             : Terms{o.P.data, o.P.ld, o.AuT.data + (j - ndx), o.AuT.ld, nv};
    sweep(y, pm, 0, ndx);

    // R(:, j) = Hᵀ·(Jδᵀ·Y)(:, j), where (Jδᵀ·Y)_q differs from Y_q in its first nb rows, and
    // w = (Jxᵀ·Y + Nᵀ·Jδᵀ·Y)(:, j); both take [Bδᵀ; Bxᵀ]·Y(:nb, j), formed in one sweep.
    double* g = o.g;
    for (Index i = 0; i < 2 * nb; ++i) g[i] = 0.0;
    sweep(g, Terms{o.Gt.data, o.Gt.ld, y, 1, nb}, 0, 2 * nb);
    double* r = o.r;
    double* w = o.w;
    for (Index a = 0; a < nb; ++a) {
      r[a] = hq * g[a] + hv * y[nv + a];
      w[a] = g[nb + a];
      w[nv + a] = y[nv + a] + c * g[a];
    }
    for (Index i = nb; i < nv; ++i) {
      r[i] = hq * y[i] + hv * y[nv + i];
      w[i] = y[i];
    }
    for (Index i = nv + nb; i < ndx; ++i) w[i] = y[i] + c * y[i - nv];

    // Q(:, j) += w + (Mᵀ·R)(:, j) on the rows kept: Qxx's lower triangle, all of Qxu (the
    // column-major form the gains solve reads) and Quu's lower triangle.
    const Terms mr{o.AxT.data, o.AxT.ld, r, 1, nv};
    if (j < ndx) {
      double* qj = o.Qxx.col(j);
      for (Index i = j; i < ndx; ++i) qj[i] += w[i];
      sweep(qj, mr, j, ndx);
    } else {
      const Index a = j - ndx;
      double* qj = o.Qxu.col(a);
      for (Index i = 0; i < ndx; ++i) qj[i] += w[i];
      sweep(qj, mr, 0, ndx);
      sweep(o.Quu.col(a), Terms{o.AuT.data, o.AuT.ld, r, 1, nv}, a, o.nu);
    }
  }

  // The same factors for the gradient: q += [Fx Fu]ᵀ·V'x.
  const double* vx = o.vx;
  double* q = o.qx;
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
    o.r[i] = hq * o.z[i] + hv * vx[nv + i];
  }
  sweep(q, Terms{o.AxT.data, o.AxT.ld, o.r, 1, nv}, 0, ndx);
  sweep(o.qu, Terms{o.AuT.data, o.AuT.ld, o.r, 1, nv}, 0, o.nu);
}

}  // namespace

void TransitionProducts::accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                                    const Eigen::VectorXd& Vx, QBlocks Q) {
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
                   g_.data(),
                   r_.data(),
                   w_.data(),
                   z_.data(),
                   Q.x.data(),
                   Q.u.data()};
  accumulateColumns(o);
}

}  // namespace quadmpc::solver
