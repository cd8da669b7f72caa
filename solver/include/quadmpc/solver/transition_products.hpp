#pragma once
// The backward pass's products with the transition Jacobians, in the factored form of a
// second-order step (TransitionFactors, action.hpp):
//   Q += [Fx Fu]ᵀ·V'xx·[Fx Fu]  (lower triangle),  q += [Fx Fu]ᵀ·V'x.
// With [Fx Fu] = [Jx 0] + Jδ·([N 0] + H·M), M = [Ax Au] (nv × (ndx + nu)), the only dense
// products are (V'xx·Jδ·H)·M (ndx × nv × (ndx + nu)) and Mᵀ·(Hᵀ·Jδᵀ·Y) (lower triangle, inner
// size nv): about half the multiply-adds of the dense V'xx·[Fx Fu] and [Fx Fu]ᵀ·W. Everything
// else is a copy, a scaled sum, or an nb × nb block product.
#include "quadmpc/solver/action.hpp"

namespace quadmpc::solver {

class TransitionProducts {
 public:
  // Work space for ndx = 2·nv and controls up to nu_max; allocates here only.
  TransitionProducts(int ndx, int nu_max);

  // Q: (ndx + nu) square, only its lower triangle is updated; q: ndx + nu. Allocation-free.
  void accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx, const Eigen::VectorXd& Vx,
                  MatrixRef Q, VectorRef q);

 private:
  // NB: nb at compile time (Eigen::Dynamic for any).
  template <int NB>
  void accumulate(const TransitionFactors& f, const Eigen::MatrixXd& Vxx, const Eigen::VectorXd& Vx,
                  MatrixRef Q, VectorRef q);

  int ndx_;
  int nv_;
  Eigen::MatrixXd P_;  // V'xx·Jδ·H                                 ndx × nv
  Eigen::MatrixXd M_;  // [Ax Au]                                   nv × (ndx + nu)
  Eigen::MatrixXd Y_;  // V'xx·[Fx Fu], then Jxᵀ·Y + Nᵀ·Jδᵀ·Y       ndx × (ndx + nu)
  Eigen::MatrixXd R_;  // Hᵀ·Jδᵀ·Y                                  nv × (ndx + nu)
  Eigen::MatrixXd col_block_;  // first nb columns of V'xx·Jδ       ndx × nb (nb ≤ nv)
  Eigen::MatrixXd row_block_;  // first nb rows of Jδᵀ·Y, Jxᵀ·Y     nb × (ndx + nu)
  Eigen::VectorXd z_;          // Jδᵀ·V'x                                   ndx
  Eigen::VectorXd r_;          // Hᵀ·Jδᵀ·V'x                                nv
};

}  // namespace quadmpc::solver
