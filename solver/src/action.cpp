#include "quadmpc/solver/action.hpp"

#include <limits>
#include <stdexcept>

namespace quadmpc::solver {

ActionDataAbstract::ActionDataAbstract(const ActionModelAbstract& model) {
  const int nx = model.state().nx();
  const int ndx = model.state().ndx();
  const int nu = model.nu();
  xnext = Eigen::VectorXd::Zero(nx);
  Fx = Eigen::MatrixXd::Zero(ndx, ndx);
  Fu = Eigen::MatrixXd::Zero(ndx, nu);
  Lx = Eigen::VectorXd::Zero(ndx);
  Lu = Eigen::VectorXd::Zero(nu);
  Lxx = Eigen::MatrixXd::Zero(ndx, ndx);
  Luu = Eigen::MatrixXd::Zero(nu, nu);
  Lxu = Eigen::MatrixXd::Zero(ndx, nu);
  r = Eigen::VectorXd::Zero(model.nr());
  cost_support = DerivativeSupport::all(ndx);
  ownScratchFor(model);
}

ActionModelAbstract::ActionModelAbstract(std::shared_ptr<const StateAbstract> state, int nu, int nr)
    : state_(std::move(state)), nu_(nu), nr_(nr) {
  if (!state_) throw std::invalid_argument("ActionModelAbstract: null state");
  if (nu < 0 || nr < 0) throw std::invalid_argument("ActionModelAbstract: negative dimension");
  u_zero_ = Eigen::VectorXd::Zero(nu);
  const double inf = std::numeric_limits<double>::infinity();
  u_lb_ = Eigen::VectorXd::Constant(nu, -inf);
  u_ub_ = Eigen::VectorXd::Constant(nu, inf);
}

void ActionModelAbstract::calc(ActionDataAbstract& data, ConstVectorRef x) const {
  calc(data, x, u_zero_);
}

void ActionModelAbstract::calcDiff(ActionDataAbstract& data, ConstVectorRef x) const {
  calcDiff(data, x, u_zero_);
}

void ActionModelAbstract::calcAndDiff(ActionDataAbstract& data, ConstVectorRef x,
                                      ConstVectorRef u) const {
  calc(data, x, u);
  calcDiff(data, x, u);
}

void ActionModelAbstract::calcAndDiff(ActionDataAbstract& data, ConstVectorRef x) const {
  calc(data, x);
  calcDiff(data, x);
}

std::shared_ptr<ActionDataAbstract> ActionModelAbstract::createData() const {
  return std::make_shared<ActionDataAbstract>(*this);
}

void ActionModelAbstract::reserveScratch(Scratch&) const {}

void ActionModelAbstract::setControlBounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub) {
  if (lb.size() != nu_ || ub.size() != nu_) {
    throw std::invalid_argument("setControlBounds: bounds must have size nu");
  }
  if ((lb.array() > ub.array()).any()) {
    throw std::invalid_argument("setControlBounds: lower bound above upper bound");
  }
  u_lb_ = lb;
  u_ub_ = ub;
  has_control_limits_ = lb.array().isFinite().any() || ub.array().isFinite().any();
}

}  // namespace quadmpc::solver
