#pragma once
// The backward pass's products with the transition Jacobians, in the factored form of a
// second-order step (TransitionFactors, action.hpp):
//   Q += [Fx Fu]ᵀ·V'xx·[Fx Fu],  q += [Fx Fu]ᵀ·V'x  (Q by the blocks of QBlocks).
// With [Fx Fu] = [Jx 0] + Jδ·([N 0] + H·M), M = [Ax Au] (nv × (ndx + nu)), the only dense
// products are (V'xx·Jδ·H)·M (ndx × nv × (ndx + nu)) and Mᵀ·(Hᵀ·Jδᵀ·Y) (lower triangle, inner
// size nv): about half the multiply-adds of the dense V'xx·[Fx Fu] and [Fx Fu]ᵀ·W. Everything
// else is a scaled sum or an nb × nb block product, done block of columns by block of columns in
// the same sweeps as the products (column_sweeps.hpp), so each column of the work matrices is
// formed in one pass and each loaded pack of P or Mᵀ feeds two target columns.
#include "quadmpc/solver/action.hpp"

namespace quadmpc::solver {

// The blocks of Q = [Qxx Qxu; Qux Quu] and q = [Qx; Qu] the backward pass keeps, in its own
// storage: Qxx and Quu by their lower triangles, Qxu (ndx × nu) whole.
struct QBlocks {
  MatrixRef xx;
  MatrixRef xu;
  MatrixRef uu;
  VectorRef x;
  VectorRef u;
};

class TransitionProducts {
 public:
  // Work space for ndx = 2·nv and controls up to nu_max; allocates here only.
  TransitionProducts(int ndx, int nu_max);

  // Q += [Fx Fu]ᵀ·V'xx·[Fx Fu], q += [Fx Fu]ᵀ·V'x: the lower triangles of Q.xx and Q.uu (their
  // strict upper triangles are left untouched), all of Q.xu. Allocation-free.
  void accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx, const Eigen::VectorXd& Vx,
                  QBlocks Q);
  // The same for the target columns [first, end) of [Q.xx Q.xu; · Q.uu] (x columns, then u
  // columns), and q only when `gradient`: what one thread of the parallel backward pass forms
  // (each thread with its own TransitionProducts). Columns are formed exactly as accumulate()
  // forms them when `first` is even.
  void accumulateColumns(const TransitionFactors& f, const Eigen::MatrixXd& Vxx,
                         const Eigen::VectorXd& Vx, QBlocks Q, Eigen::Index first, Eigen::Index end,
                         bool gradient);

 private:
  int ndx_;
  int nv_;
  Eigen::MatrixXd VJd_;  // first nb columns of V'xx·Jδ                 ndx × nb (nb ≤ nv)
  Eigen::MatrixXd P_;    // V'xx·Jδ·H                                   ndx × nv
  Eigen::MatrixXd Y_;    // V'xx·[Fx Fu]                                ndx × (ndx + nu)
  Eigen::MatrixXd Gt_;   // [Bδᵀ; Bxᵀ]                                 2·nb × nb
  Eigen::VectorXd g_;    // Gt·Y(:nb, j)                                2·nb
  Eigen::MatrixXd R_;    // a block's columns of Hᵀ·Jδᵀ·Y, then Hᵀ·Jδᵀ·V'x    nv × 2
  Eigen::MatrixXd W_;    // a block's columns of Jxᵀ·Y + Nᵀ·Jδᵀ·Y          ndx × 2
  Eigen::VectorXd z_;    // (Jδᵀ·V'x)_q                                 nv
};

}  // namespace quadmpc::solver
