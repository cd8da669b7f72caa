#pragma once
// The state space of an optimal control problem: a manifold of dimension ndx embedded in nx
// coordinates. Second-order systems split the state as x = [q; v] with q on a configuration
// manifold (nq coordinates, nv tangent directions) and v in R^nv, so ndx = 2·nv. First-order
// Euclidean systems report nv = 0.
#include "quadmpc/solver/types.hpp"

namespace quadmpc::solver {

class StateAbstract {
 public:
  StateAbstract(int nx, int ndx, int nq, int nv);
  virtual ~StateAbstract() = default;

  int nx() const { return nx_; }
  int ndx() const { return ndx_; }
  int nq() const { return nq_; }
  int nv() const { return nv_; }
  // True when the state is [q; v] and integrators may treat it as a mechanical system.
  bool isSecondOrder() const { return nv_ > 0 && nq_ + nv_ == nx_ && 2 * nv_ == ndx_; }

  // A neutral state (origin of the manifold).
  virtual Eigen::VectorXd zero() const = 0;
  // dx = x1 ⊖ x0: the tangent vector at x0 that reaches x1.
  virtual void diff(ConstVectorRef x0, ConstVectorRef x1, VectorRef dx) const = 0;
  // xout = x ⊕ dx. xout must not alias x.
  virtual void integrate(ConstVectorRef x, ConstVectorRef dx, VectorRef xout) const = 0;
  // Jacobians of diff(x0, x1) with respect to x0 (J0) and x1 (J1), both ndx × ndx.
  virtual void Jdiff(ConstVectorRef x0, ConstVectorRef x1, MatrixRef J0, MatrixRef J1,
                     Jacobian which = Jacobian::kBoth) const = 0;
  // Jacobians of integrate(x, dx) with respect to x (Jx) and dx (Jdx), both ndx × ndx.
  virtual void Jintegrate(ConstVectorRef x, ConstVectorRef dx, MatrixRef Jx, MatrixRef Jdx,
                          Jacobian which = Jacobian::kBoth) const = 0;
  // out = Jdx·A, with Jdx = ∂integrate(x, dx)/∂dx and A of ndx rows (out must not alias A).
  // scratch is ndx × ndx work space. The default forms Jdx densely; states whose Jdx is mostly
  // identity (Euclidean, multibody) override it to skip the dense product.
  // Size nb of the leading block outside which the Jacobians of diff and integrate are ±identity
  // (block diagonal [dense nb × nb, ±I]); ndx when nothing is known. Lets residuals and
  // integrators skip products with identity blocks.
  virtual int jacobianDenseBlock() const { return ndx_; }
  // Only the leading nb × nb blocks (nb = jacobianDenseBlock()), the parts that depend on the
  // point, for callers that keep the constant rest (set once, e.g. by a Jdiff at another point)
  // or never read it. Jdiff's Jacobian which (kFirst or kSecond) into block; Jintegrate's Jx and
  // Jdx into Bx, Bdx. The defaults handle nb = 0 and nb = ndx; states with 0 < nb < ndx override
  // them (the defaults then form the whole Jacobians in temporaries, which allocates).
  virtual void JdiffDenseBlock(ConstVectorRef x0, ConstVectorRef x1, MatrixRef block,
                               Jacobian which) const;
  virtual void JintegrateDenseBlocks(ConstVectorRef x, ConstVectorRef dx, MatrixRef Bx,
                                     MatrixRef Bdx) const;
  virtual void multiplyJintegrateDx(ConstVectorRef x, ConstVectorRef dx, ConstMatrixRef A,
                                    MatrixRef out, MatrixRef scratch) const;

 private:
  int nx_;
  int ndx_;
  int nq_;
  int nv_;
};

}  // namespace quadmpc::solver
