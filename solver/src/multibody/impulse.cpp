#include "quadmpc/solver/multibody/impulse.hpp"

#include <stdexcept>

#include "quadmpc/dynamics/derivatives.hpp"

namespace quadmpc::solver {
namespace {

const StateMultibody& checkedState(const std::shared_ptr<const StateMultibody>& state) {
  if (!state) throw std::invalid_argument("ActionModelImpulse: null state");
  return *state;
}

}  // namespace

ActionDataImpulse::ActionDataImpulse(const ActionModelImpulse& model)
    : ActionDataAbstract(model),
      multibody(model.robot(), 0),
      // The sums are formed in this data's Lx … Lxu directly (nu = 0: Lu, Luu, Lxu are empty).
      costs(
          model.costs().createData(&multibody, CostDerivativeTargets{&Lx, &Lu, &Lxx, &Luu, &Lxu})) {
  multibody.contacts = &model.impulses();
  constraints = costs->constraints;
}

void ActionModelImpulse::reserveScratch(Scratch& scratch) const {
  reserveMultibodyWorkspace(scratch, *model_);
}

dynamics::Data& ActionModelImpulse::workspace(ActionDataImpulse& d) const {
  dynamics::Data& pin = multibodyWorkspace(*d.scratch, *model_);
  d.multibody.pin = &pin;
  return pin;
}

ActionModelImpulse::ActionModelImpulse(std::shared_ptr<const StateMultibody> state,
                                       std::shared_ptr<CostSum> costs,
                                       const dynamics::ContactSet& impulses)
    : ActionModelAbstract(state, 0),
      model_(checkedState(state).modelPtr()),
      costs_(std::move(costs)),
      impulses_(impulses) {
  if (!costs_) throw std::invalid_argument("ActionModelImpulse: null costs");
  if (costs_->nu() != 0 || costs_->state().ndx() != this->state().ndx()) {
    throw std::invalid_argument("ActionModelImpulse: the cost sum must have nu = 0");
  }
  if (impulses.frame != dynamics::ReferenceFrame::LocalWorldAligned) {
    throw std::invalid_argument("ActionModelImpulse: impulses must be LOCAL_WORLD_ALIGNED");
  }
}

void ActionModelImpulse::calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const {
  auto& d = static_cast<ActionDataImpulse&>(data);
  const int nq = state().nq(), nv = state().nv();
  auto& pin = workspace(d);
  const auto& vplus = dynamics::impulseDynamics(*model_, pin, x.head(nq), x.tail(nv), impulses_);
  d.multibody.lambda = pin.lambda;
  d.xnext.head(nq) = x.head(nq);
  d.xnext.tail(nv) = vplus;
  costs_->calc(*d.costs, x, u);
  d.cost = d.costs->cost;
}

void ActionModelImpulse::calcDiff(ActionDataAbstract& data, ConstVectorRef x,
                                  ConstVectorRef u) const {
  auto& d = static_cast<ActionDataImpulse&>(data);
  const int nq = state().nq(), nv = state().nv();
  auto& pin = workspace(d);
  const auto q = x.head(nq);
  // v⁺, Λ and [∂v⁺/∂q | ∂v⁺/∂v] in pin.ddq_dx, [∂Λ/∂q | ∂Λ/∂v] in pin.dlambda_dx.
  dynamics::computeImpulseDynamicsDerivatives(*model_, pin, q, x.tail(nv), impulses_);
  d.multibody.lambda = pin.lambda;
  d.xnext.head(nq) = q;
  d.xnext.tail(nv) = pin.ddq;
  d.Fx.setZero();
  d.Fx.topLeftCorner(nv, nv).setIdentity();
  d.Fx.bottomRows(nv) = pin.ddq_dx;

  costs_->calcDiff(*d.costs, x, u);  // into d.Lx, d.Lxx (the cost data's targets)
  d.cost_support = d.costs->written;
}

std::shared_ptr<ActionDataAbstract> ActionModelImpulse::createData() const {
  return std::make_shared<ActionDataImpulse>(*this);
}

}  // namespace quadmpc::solver
