#include "quadmpc/solver/state.hpp"

#include <stdexcept>

#include "quadmpc/solver/state_vector.hpp"

namespace quadmpc::solver {

StateAbstract::StateAbstract(int nx, int ndx, int nq, int nv)
    : nx_(nx), ndx_(ndx), nq_(nq), nv_(nv) {
  if (nx <= 0 || ndx <= 0 || nq < 0 || nv < 0) {
    throw std::invalid_argument("StateAbstract: dimensions must be positive");
  }
}

void StateAbstract::multiplyJintegrateDx(ConstVectorRef x, ConstVectorRef dx, ConstMatrixRef A,
                                         MatrixRef out, MatrixRef scratch) const {
  Jintegrate(x, dx, scratch, scratch, Jacobian::kSecond);
  out.noalias() = scratch * A;
}

void StateAbstract::JdiffDenseBlock(ConstVectorRef x0, ConstVectorRef x1, MatrixRef block,
                                    Jacobian which) const {
  if (which == Jacobian::kBoth) throw std::invalid_argument("JdiffDenseBlock: one Jacobian");
  const int nb = jacobianDenseBlock();
  if (nb == 0) return;
  if (nb == ndx_) {
    Jdiff(x0, x1, block, block, which);
    return;
  }
  Eigen::MatrixXd J(ndx_, ndx_);
  Jdiff(x0, x1, J, J, which);
  block = J.topLeftCorner(nb, nb);
}

void StateAbstract::JintegrateDenseBlocks(ConstVectorRef x, ConstVectorRef dx, MatrixRef Bx,
                                          MatrixRef Bdx) const {
  const int nb = jacobianDenseBlock();
  if (nb == 0) return;
  if (nb == ndx_) {
    Jintegrate(x, dx, Bx, Bdx, Jacobian::kBoth);
    return;
  }
  Eigen::MatrixXd Jx(ndx_, ndx_), Jdx(ndx_, ndx_);
  Jintegrate(x, dx, Jx, Jdx, Jacobian::kBoth);
  Bx = Jx.topLeftCorner(nb, nb);
  Bdx = Jdx.topLeftCorner(nb, nb);
}

StateVector::StateVector(int nx) : StateAbstract(nx, nx, nx, 0) {}

StateVector::StateVector(int nx, int nq, int nv) : StateAbstract(nx, nx, nq, nv) {}

StateVector StateVector::secondOrder(int nv) {
  return StateVector(2 * nv, nv, nv);
}

Eigen::VectorXd StateVector::zero() const {
  return Eigen::VectorXd::Zero(nx());
}

void StateVector::diff(ConstVectorRef x0, ConstVectorRef x1, VectorRef dx) const {
  dx.noalias() = x1 - x0;
}

void StateVector::integrate(ConstVectorRef x, ConstVectorRef dx, VectorRef xout) const {
  xout.noalias() = x + dx;
}

void StateVector::Jdiff(ConstVectorRef, ConstVectorRef, MatrixRef J0, MatrixRef J1,
                        Jacobian which) const {
  if (which != Jacobian::kSecond) J0 = -Eigen::MatrixXd::Identity(ndx(), ndx());
  if (which != Jacobian::kFirst) J1.setIdentity();
}

void StateVector::Jintegrate(ConstVectorRef, ConstVectorRef, MatrixRef Jx, MatrixRef Jdx,
                             Jacobian which) const {
  if (which != Jacobian::kSecond) Jx.setIdentity();
  if (which != Jacobian::kFirst) Jdx.setIdentity();
}

void StateVector::multiplyJintegrateDx(ConstVectorRef, ConstVectorRef, ConstMatrixRef A,
                                       MatrixRef out, MatrixRef) const {
  out = A;
}

}  // namespace quadmpc::solver
