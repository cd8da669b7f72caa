#include "quadmpc/solver/transition_products.hpp"

namespace quadmpc::solver {

TransitionProducts::TransitionProducts(int ndx, int nu_max) : ndx_(ndx), nv_(ndx / 2) {
  const int m = ndx + nu_max;
  P_ = Eigen::MatrixXd::Zero(ndx, nv_);
  M_ = Eigen::MatrixXd::Zero(nv_, m);
  Y_ = Eigen::MatrixXd::Zero(ndx, m);
  R_ = Eigen::MatrixXd::Zero(nv_, m);
  col_block_ = Eigen::MatrixXd::Zero(ndx, nv_);
  row_block_ = Eigen::MatrixXd::Zero(nv_, m);
  z_ = Eigen::VectorXd::Zero(ndx);
  r_ = Eigen::VectorXd::Zero(nv_);
}

namespace {

// The nb-wide pieces of the products: Jx = blkdiag(Bx, I) and Jδ = blkdiag(Bδ, I). NB is nb at
// compile time when known (6 for a free flyer), so Eigen unrolls these small products.
template <int NB>
struct BlockProducts {
  // The first nb columns of out = V·J (out has V's rows).
  static void columns(const Eigen::MatrixXd& V, const Eigen::MatrixXd& J, int nb,
                      Eigen::MatrixXd& out) {
    out.template leftCols<NB>(nb).noalias() =
        V.template leftCols<NB>(nb).lazyProduct(J.template topLeftCorner<NB, NB>(nb, nb));
  }
  // out = Bᵀ·rows for the nb × nb block B of J.
  template <typename Rows, typename Out>
  static void rows(const Eigen::MatrixXd& J, int nb, const Rows& rows, Out&& out) {
    out.noalias() = J.template topLeftCorner<NB, NB>(nb, nb).transpose().lazyProduct(rows);
  }
};

}  // namespace

// Notation of TransitionFactors: Jx = blkdiag(Bx, I), Jδ = blkdiag(Bδ, I) with nb × nb blocks,
// N = [0 c·I; 0 0] (ndx × ndx), H = [hq·I; hv·I] (ndx × nv), subscripts q and v for the first and
// second halves of the rows or columns. Products with Jx, Jδ, N, H are a scaled sum of halves plus
// a correction of nb rows or columns.
void TransitionProducts::accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                                    const Eigen::VectorXd& Vx, MatrixRef Q, VectorRef q) {
  if (f.nb == 6) {
    accumulate<6>(f, Vxx, Vx, Q, q);
  } else {
    accumulate<Eigen::Dynamic>(f, Vxx, Vx, Q, q);
  }
}

template <int NB>
void TransitionProducts::accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                                    const Eigen::VectorXd& Vx, MatrixRef Q, VectorRef q) {
  using Blocks = BlockProducts<NB>;
  const int ndx = ndx_, nv = nv_, nb = f.nb;
  const int nu = static_cast<int>(f.Au->cols());
  const int m = ndx + nu;

  // P = V'·Jδ·H = hq·(V'·Jδ)_q + hv·V'_v; (V'·Jδ)_q differs from V'_q in its first nb columns.
  auto VJd = col_block_.leftCols(nb);
  Blocks::columns(Vxx, *f.Jdx, nb, col_block_);
  P_.noalias() = f.hq * Vxx.leftCols(nv) + f.hv * Vxx.rightCols(nv);
  P_.leftCols(nb) += f.hq * (VJd - Vxx.leftCols(nb));

  auto M = M_.leftCols(m);
  M.leftCols(ndx) = *f.Ax;
  M.rightCols(nu) = *f.Au;

  // Y = V'·[Fx Fu] = V'·[Jx 0] + (V'·Jδ)·[N 0] + P·M.
  auto Y = Y_.leftCols(m);
  Y.leftCols(ndx) = Vxx;
  Blocks::columns(Vxx, *f.Jx, nb, Y_);
  Y.middleCols(nv, nv) += f.c * Vxx.leftCols(nv);
  Y.middleCols(nv, nb) += f.c * (VJd - Vxx.leftCols(nb));
  Y.rightCols(nu).setZero();
  Y.noalias() += P_ * M;

  // [Fx Fu]ᵀ·Y = [Jxᵀ·Y + Nᵀ·Jδᵀ·Y; 0] + Mᵀ·R with R = Hᵀ·Jδᵀ·Y; (Jδᵀ·Y)_q differs from Y_q in
  // its first nb rows.
  auto JdY = row_block_.topLeftCorner(nb, m);
  Blocks::rows(*f.Jdx, nb, Y.template topRows<NB>(nb), JdY);
  auto R = R_.leftCols(m);
  R.noalias() = f.hq * Y.topRows(nv) + f.hv * Y.bottomRows(nv);
  R.topRows(nb) += f.hq * (JdY - Y.topRows(nb));
  // Y becomes Jxᵀ·Y + Nᵀ·Jδᵀ·Y in place: velocity rows first, while the top rows are still Y_q.
  Y.bottomRows(nv) += f.c * Y.topRows(nv);
  Y.middleRows(nv, nb) += f.c * (JdY - Y.topRows(nb));
  auto JxY = row_block_.topLeftCorner(nb, m);  // JdY is no longer needed
  Blocks::rows(*f.Jx, nb, Y.template topRows<NB>(nb), JxY);
  Y.topRows(nb) = JxY;
  // Its columns past ndx fall in the upper triangle of Q: only the state block is added.
  Q.topLeftCorner(ndx, ndx).triangularView<Eigen::Lower>() += Y.leftCols(ndx);
  Q.topLeftCorner(m, m).triangularView<Eigen::Lower>() += M.transpose() * R;

  // The same factors for the gradient: [Fx Fu]ᵀ·V'x.
  const auto Bx = f.Jx->topLeftCorner(nb, nb);
  const auto Bd = f.Jdx->topLeftCorner(nb, nb);
  z_ = Vx;
  z_.head(nb).noalias() = Bd.transpose() * Vx.head(nb);
  r_.noalias() = f.hq * z_.head(nv) + f.hv * z_.tail(nv);
  auto qx = q.head(ndx);
  qx.tail(ndx - nb) += Vx.tail(ndx - nb);
  qx.head(nb).noalias() += Bx.transpose() * Vx.head(nb);
  qx.tail(nv) += f.c * z_.head(nv);
  q.head(m).noalias() += M.transpose() * r_;
}

}  // namespace quadmpc::solver
