#include "quadmpc/solver/differential_action.hpp"

#include <stdexcept>

namespace quadmpc::solver {

DifferentialActionDataAbstract::DifferentialActionDataAbstract(
    const DifferentialActionModelAbstract& model) {
  const int nv = model.state().nv();
  const int ndx = model.state().ndx();
  const int nu = model.nu();
  xout = Eigen::VectorXd::Zero(nv);
  Fx = RowMatrixXd::Zero(nv, ndx);
  Fu = RowMatrixXd::Zero(nv, nu);
  Lx = Eigen::VectorXd::Zero(ndx);
  Lu = Eigen::VectorXd::Zero(nu);
  Lxx = Eigen::MatrixXd::Zero(ndx, ndx);
  Luu = Eigen::MatrixXd::Zero(nu, nu);
  Lxu = Eigen::MatrixXd::Zero(ndx, nu);
  cost_support = DerivativeSupport::all(ndx);
  ownScratchFor(model);
}

DifferentialActionModelAbstract::DifferentialActionModelAbstract(
    std::shared_ptr<const StateAbstract> state, int nu)
    : state_(std::move(state)), nu_(nu) {
  if (!state_) throw std::invalid_argument("DifferentialActionModel: null state");
  if (!state_->isSecondOrder()) {
    throw std::invalid_argument("DifferentialActionModel: the state must be [q; v]");
  }
  if (nu < 0) throw std::invalid_argument("DifferentialActionModel: negative nu");
  u_zero_ = Eigen::VectorXd::Zero(nu);
}

void DifferentialActionModelAbstract::calc(DifferentialActionDataAbstract& data,
                                           ConstVectorRef x) const {
  calc(data, x, u_zero_);
}

void DifferentialActionModelAbstract::calcDiff(DifferentialActionDataAbstract& data,
                                               ConstVectorRef x) const {
  calcDiff(data, x, u_zero_);
}

void DifferentialActionModelAbstract::calcAndDiff(DifferentialActionDataAbstract& data,
                                                  ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
  calcDiff(data, x, u);
}

void DifferentialActionModelAbstract::reserveScratch(Scratch&) const {}

std::shared_ptr<DifferentialActionDataAbstract> DifferentialActionModelAbstract::createData()
    const {
  return std::make_shared<DifferentialActionDataAbstract>(*this);
}

}  // namespace quadmpc::solver
