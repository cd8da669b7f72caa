#include "quadmpc/solver/differential_action_costed.hpp"

#include <stdexcept>

namespace quadmpc::solver {

DifferentialActionDataCosted::DifferentialActionDataCosted(
    const DifferentialActionModelCosted& model)
    : DifferentialActionDataAbstract(model),
      dynamics(model.dynamics().createData()),
      costs(model.costs().createData(dynamics.get(),
                                     CostDerivativeTargets{&Lx, &Lu, &Lxx, &Luu, &Lxu})) {
  constraints = costs->constraints;
}

DifferentialActionModelCosted::DifferentialActionModelCosted(
    std::shared_ptr<const DifferentialDynamicsAbstract> dynamics, std::shared_ptr<CostSum> costs)
    : DifferentialActionModelAbstract(dynamics ? dynamics->statePtr() : nullptr,
                                      dynamics ? dynamics->nu() : 0),
      dynamics_(std::move(dynamics)),
      costs_(std::move(costs)) {
  if (!costs_) throw std::invalid_argument("DifferentialActionModelCosted: null costs");
  if (costs_->nu() != nu() || costs_->state().ndx() != state().ndx()) {
    throw std::invalid_argument("DifferentialActionModelCosted: cost dimensions differ");
  }
}

void DifferentialActionModelCosted::calc(DifferentialActionDataAbstract& data, ConstVectorRef x,
                                         ConstVectorRef u) const {
  auto& d = static_cast<DifferentialActionDataCosted&>(data);
  dynamics_->calc(*d.dynamics, x, u);
  d.xout = d.dynamics->a;
  costs_->calc(*d.costs, x, u);
  d.cost = d.costs->cost;
}

void DifferentialActionModelCosted::calc(DifferentialActionDataAbstract& data,
                                         ConstVectorRef x) const {
  auto& d = static_cast<DifferentialActionDataCosted&>(data);
  d.xout.setZero();
  costs_->calc(*d.costs, x, zeroControl());
  d.cost = d.costs->cost;
}

void DifferentialActionModelCosted::calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                                             ConstVectorRef u) const {
  auto& d = static_cast<DifferentialActionDataCosted&>(data);
  dynamics_->calcDiff(*d.dynamics, x, u);
  d.Fx = d.dynamics->Fx;
  d.Fu = d.dynamics->Fu;
  costs_->calcDiff(*d.costs, x, u);  // into d.Lx … d.Lxx (the cost data's targets)
  d.cost_support = d.costs->written;
}

void DifferentialActionModelCosted::calcDiff(DifferentialActionDataAbstract& data,
                                             ConstVectorRef x) const {
  auto& d = static_cast<DifferentialActionDataCosted&>(data);
  d.Fx.setZero();
  d.Fu.setZero();
  costs_->calcDiff(*d.costs, x, zeroControl());
  d.cost_support = d.costs->written;
}

std::shared_ptr<DifferentialActionDataAbstract> DifferentialActionModelCosted::createData() const {
  return std::make_shared<DifferentialActionDataCosted>(*this);
}

}  // namespace quadmpc::solver
