#include "quadmpc/solver/multibody/state_multibody.hpp"

#include <stdexcept>

#include "quadmpc/dynamics/configuration.hpp"

namespace quadmpc::solver {
namespace {

const dynamics::Model& checked(const std::shared_ptr<const dynamics::Model>& model) {
  if (!model) throw std::invalid_argument("StateMultibody: null model");
  return *model;
}

}  // namespace

StateMultibody::StateMultibody(std::shared_ptr<const dynamics::Model> model)
    : StateAbstract(checked(model).nq + checked(model).nv, 2 * checked(model).nv, checked(model).nq,
                    checked(model).nv),
      model_(std::move(model)) {}

Eigen::VectorXd StateMultibody::zero() const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(nx());
  x.head(nq()) = dynamics::neutral(*model_);
  return x;
}

void StateMultibody::diff(ConstVectorRef x0, ConstVectorRef x1, VectorRef dx) const {
  const int nq_ = nq(), nv_ = nv();
  dynamics::difference(*model_, x0.head(nq_), x1.head(nq_), dx.head(nv_));
  dx.tail(nv_) = x1.tail(nv_) - x0.tail(nv_);
}

void StateMultibody::integrate(ConstVectorRef x, ConstVectorRef dx, VectorRef xout) const {
  const int nq_ = nq(), nv_ = nv();
  dynamics::integrate(*model_, x.head(nq_), dx.head(nv_), xout.head(nq_));
  xout.tail(nv_) = x.tail(nv_) + dx.tail(nv_);
}

// The velocity part is Euclidean, so only the configuration block is not ±identity.
void StateMultibody::Jdiff(ConstVectorRef x0, ConstVectorRef x1, MatrixRef J0, MatrixRef J1,
                           Jacobian which) const {
  const int nq_ = nq(), nv_ = nv();
  if (which != Jacobian::kSecond) {
    J0.setZero();
    dynamics::dDifference(*model_, x0.head(nq_), x1.head(nq_), J0.topLeftCorner(nv_, nv_),
                          dynamics::Argument::First);
    J0.bottomRightCorner(nv_, nv_).diagonal().setConstant(-1.0);
  }
  if (which != Jacobian::kFirst) {
    J1.setZero();
    dynamics::dDifference(*model_, x0.head(nq_), x1.head(nq_), J1.topLeftCorner(nv_, nv_),
                          dynamics::Argument::Second);
    J1.bottomRightCorner(nv_, nv_).diagonal().setOnes();
  }
}

void StateMultibody::Jintegrate(ConstVectorRef x, ConstVectorRef dx, MatrixRef Jx, MatrixRef Jdx,
                                Jacobian which) const {
  const int nq_ = nq(), nv_ = nv();
  if (which != Jacobian::kSecond) {
    Jx.setZero();
    dynamics::dIntegrate(*model_, x.head(nq_), dx.head(nv_), Jx.topLeftCorner(nv_, nv_),
                         dynamics::Argument::First);
    Jx.bottomRightCorner(nv_, nv_).diagonal().setOnes();
  }
  if (which != Jacobian::kFirst) {
    Jdx.setZero();
    dynamics::dIntegrate(*model_, x.head(nq_), dx.head(nv_), Jdx.topLeftCorner(nv_, nv_),
                         dynamics::Argument::Second);
    Jdx.bottomRightCorner(nv_, nv_).diagonal().setOnes();
  }
}

void StateMultibody::JdiffDenseBlock(ConstVectorRef x0, ConstVectorRef x1, MatrixRef block,
                                     Jacobian which) const {
  if (which == Jacobian::kBoth) throw std::invalid_argument("JdiffDenseBlock: one Jacobian");
  const int nb = jacobianDenseBlock();
  if (nb == 0) return;
  const int nq_ = nq();
  const auto arg =
      which == Jacobian::kFirst ? dynamics::Argument::First : dynamics::Argument::Second;
  dynamics::dDifferenceBaseBlock(x0.head(nq_), x1.head(nq_), block, arg);
}

void StateMultibody::JintegrateDenseBlocks(ConstVectorRef x, ConstVectorRef dx, MatrixRef Bx,
                                           MatrixRef Bdx) const {
  const int nb = jacobianDenseBlock();
  if (nb == 0) return;
  (void)x;  // the integrate Jacobians of a free flyer depend on the step alone
  dynamics::dIntegrateBaseBlocks(dx.head(nv()), Bx, Bdx);
}

void StateMultibody::multiplyJintegrateDx(ConstVectorRef x, ConstVectorRef dx, ConstMatrixRef A,
                                          MatrixRef out, MatrixRef scratch) const {
  const int nq_ = nq(), nv_ = nv();
  auto Jq = scratch.topLeftCorner(nv_, nv_);
  dynamics::dIntegrate(*model_, x.head(nq_), dx.head(nv_), Jq, dynamics::Argument::Second);
  const int nb = model_->floating() ? 6 : 0;
  out = A;
  if (nb > 0) {
    // The free-flyer block of a joint-space dIntegrate is identity off the 6 × 6 base block.
    out.topRows(nb).noalias() = Jq.topLeftCorner(nb, nb) * A.topRows(nb);
  }
}

}  // namespace quadmpc::solver
