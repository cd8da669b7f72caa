#pragma once
// The state of a rigid-body system x = [q; v] on the configuration manifold of a dynamics::Model
// (for a floating base, q = [position, quaternion xyzw, joints], v = [base linear and angular
// velocity in the base frame, joint velocities]). nx = nq + nv and ndx = 2·nv; the q part of
// every tangent vector uses the model's convention (q ⊕ ε·e_k), the same as the derivatives of
// quadmpc::dynamics, so Jacobians from both compose without conversion.
#include <memory>

#include "quadmpc/dynamics/model.hpp"
#include "quadmpc/solver/state.hpp"

namespace quadmpc::solver {

class StateMultibody final : public StateAbstract {
 public:
  explicit StateMultibody(std::shared_ptr<const dynamics::Model> model);

  // The neutral configuration with zero velocity.
  Eigen::VectorXd zero() const override;
  void diff(ConstVectorRef x0, ConstVectorRef x1, VectorRef dx) const override;
  void integrate(ConstVectorRef x, ConstVectorRef dx, VectorRef xout) const override;
  void Jdiff(ConstVectorRef x0, ConstVectorRef x1, MatrixRef J0, MatrixRef J1,
             Jacobian which = Jacobian::kBoth) const override;
  void Jintegrate(ConstVectorRef x, ConstVectorRef dx, MatrixRef Jx, MatrixRef Jdx,
                  Jacobian which = Jacobian::kBoth) const override;
  // Jdx = blkdiag(∂(q ⊕ dq)/∂dq, I), and for a floating base ∂(q ⊕ dq)/∂dq is itself identity
  // outside its 6 × 6 base block: only those rows of A are multiplied.
  // The free-flyer's 6 × 6 block (0 for a fixed base).
  int jacobianDenseBlock() const override { return model_->floating() ? 6 : 0; }
  void multiplyJintegrateDx(ConstVectorRef x, ConstVectorRef dx, ConstMatrixRef A, MatrixRef out,
                            MatrixRef scratch) const override;
  // The base blocks only, from the configuration Jacobians formed on the stack.
  void JdiffDenseBlock(ConstVectorRef x0, ConstVectorRef x1, MatrixRef block,
                       Jacobian which) const override;
  void JintegrateDenseBlocks(ConstVectorRef x, ConstVectorRef dx, MatrixRef Bx,
                             MatrixRef Bdx) const override;

  const dynamics::Model& model() const { return *model_; }
  const std::shared_ptr<const dynamics::Model>& modelPtr() const { return model_; }

 private:
  std::shared_ptr<const dynamics::Model> model_;
};

}  // namespace quadmpc::solver
