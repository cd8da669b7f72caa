#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"

#include <Eigen/QR>
#include <stdexcept>

#include "quadmpc/dynamics/derivatives.hpp"

namespace quadmpc::solver {
namespace {

int jointCount(const std::shared_ptr<const StateMultibody>& state) {
  if (!state) throw std::invalid_argument("ContactFwdDynamics: null state");
  if (!state->model().floating()) {
    throw std::invalid_argument("ContactFwdDynamics: the robot needs a floating base");
  }
  return state->nv() - 6;
}

}  // namespace

DifferentialActionDataContactFwdDynamics::DifferentialActionDataContactFwdDynamics(
    const DifferentialActionModelContactFwdDynamics& model)
    : DifferentialActionDataAbstract(model),
      multibody(model.robot(), model.nu()),
      tau(Eigen::VectorXd::Zero(model.state().nv())),
      // The sums are formed in this data's Lx … Lxu directly.
      costs(
          model.costs().createData(&multibody, CostDerivativeTargets{&Lx, &Lu, &Lxx, &Luu, &Lxu})) {
  multibody.contacts = &model.contacts();
  constraints = costs->constraints;
}

DifferentialActionModelContactFwdDynamics::DifferentialActionModelContactFwdDynamics(
    std::shared_ptr<const StateMultibody> state, std::shared_ptr<CostSum> costs,
    const dynamics::ContactSet& contacts)
    : DifferentialActionModelAbstract(state, jointCount(state)),
      model_(state->modelPtr()),
      costs_(std::move(costs)),
      contacts_(contacts) {
  if (!costs_) throw std::invalid_argument("ContactFwdDynamics: null costs");
  if (costs_->nu() != nu() || costs_->state().ndx() != this->state().ndx()) {
    throw std::invalid_argument("ContactFwdDynamics: cost dimensions differ");
  }
  // Frames are checked here once; contacts changed in place later must use valid frames too.
  for (int c = 0; c < contacts_.count; ++c) {
    const int frame = contacts_.contacts[c].frame;
    if (frame < 0 || frame >= static_cast<int>(model_->frames.size())) {
      throw std::invalid_argument("ContactFwdDynamics: contact frame id out of range");
    }
  }
}

void DifferentialActionModelContactFwdDynamics::reserveScratch(Scratch& scratch) const {
  reserveMultibodyWorkspace(scratch, *model_);
}

dynamics::Data& DifferentialActionModelContactFwdDynamics::workspace(
    DifferentialActionDataContactFwdDynamics& d) const {
  dynamics::Data& pin = multibodyWorkspace(*d.scratch, *model_);
  d.multibody.pin = &pin;
  return pin;
}

void DifferentialActionModelContactFwdDynamics::calc(DifferentialActionDataAbstract& data,
                                                     ConstVectorRef x, ConstVectorRef u) const {
  auto& d = static_cast<DifferentialActionDataContactFwdDynamics&>(data);
  const int nq = state().nq(), nv = state().nv();
  auto& pin = workspace(d);
  d.tau.tail(nu()) = u;
  dynamics::contactDynamics(*model_, pin, x.head(nq), x.tail(nv), d.tau, contacts_);
  d.xout = pin.ddq;
  d.multibody.lambda = pin.lambda;
  costs_->calc(*d.costs, x, u);
  d.cost = d.costs->cost;
}

// Terminal knot: the costs need the kinematics only, but the contact-dynamics pass is the one
// that fills everything the residuals read (placements, J, velocities), so run it at τ = 0.
void DifferentialActionModelContactFwdDynamics::calc(DifferentialActionDataAbstract& data,
                                                     ConstVectorRef x) const {
  auto& d = static_cast<DifferentialActionDataContactFwdDynamics&>(data);
  const int nq = state().nq(), nv = state().nv();
  auto& pin = workspace(d);
  d.tau.setZero();
  dynamics::contactDynamics(*model_, pin, x.head(nq), x.tail(nv), d.tau, contacts_);
  d.multibody.lambda = pin.lambda;
  d.xout.setZero();
  costs_->calc(*d.costs, x, zeroControl());
  d.cost = d.costs->cost;
}

void DifferentialActionModelContactFwdDynamics::costDerivatives(
    DifferentialActionDataContactFwdDynamics& d, ConstVectorRef x, ConstVectorRef u,
    bool with_values) const {
  if (with_values) {
    costs_->calc(*d.costs, x, u);
    d.cost = d.costs->cost;
  }
  costs_->calcDiff(*d.costs, x, u);  // into d.Lx … d.Lxx (the cost data's targets)
  d.cost_support = d.costs->written;
}

void DifferentialActionModelContactFwdDynamics::dynamicsAndCostDerivatives(
    DifferentialActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u,
    bool with_cost_values) const {
  auto& d = static_cast<DifferentialActionDataContactFwdDynamics&>(data);
  const int nq = state().nq(), nv = state().nv();
  d.tau.tail(nu()) = u;
  auto& pin = workspace(d);
  // Only the joints are actuated: ∂a/∂τ is needed for their columns alone.
  dynamics::computeContactDynamicsDerivatives(*model_, pin, x.head(nq), x.tail(nv), d.tau,
                                              contacts_, nv - nu());
  d.xout = pin.ddq;
  d.multibody.lambda = pin.lambda;
  d.Fx = pin.ddq_dx;
  d.Fu = pin.ddq_dtau.rightCols(nu());
  costDerivatives(d, x, u, with_cost_values);
}

void DifferentialActionModelContactFwdDynamics::calcDiff(DifferentialActionDataAbstract& data,
                                                         ConstVectorRef x, ConstVectorRef u) const {
  dynamicsAndCostDerivatives(data, x, u, false);
}

void DifferentialActionModelContactFwdDynamics::calcDiff(DifferentialActionDataAbstract& data,
                                                         ConstVectorRef x) const {
  auto& d = static_cast<DifferentialActionDataContactFwdDynamics&>(data);
  const int nq = state().nq(), nv = state().nv();
  auto& pin = workspace(d);
  d.tau.setZero();
  dynamics::contactDynamics(*model_, pin, x.head(nq), x.tail(nv), d.tau, contacts_);
  d.multibody.lambda = pin.lambda;
  d.Fx.setZero();
  d.Fu.setZero();
  costDerivatives(d, x, zeroControl(), false);
}

// The derivative pass computes the values as well, so calc is not run separately.
void DifferentialActionModelContactFwdDynamics::calcAndDiff(DifferentialActionDataAbstract& data,
                                                            ConstVectorRef x,
                                                            ConstVectorRef u) const {
  dynamicsAndCostDerivatives(data, x, u, true);
}

std::shared_ptr<DifferentialActionDataAbstract>
DifferentialActionModelContactFwdDynamics::createData() const {
  return std::make_shared<DifferentialActionDataContactFwdDynamics>(*this);
}

Eigen::VectorXd DifferentialActionModelContactFwdDynamics::quasiStatic(
    const Eigen::VectorXd& x) const {
  const int nq = state().nq(), nv = state().nv(), nj = nu();
  if (x.size() != state().nx()) throw std::invalid_argument("quasiStatic: wrong state size");
  dynamics::Data pin(*model_);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(nv);
  dynamics::contactDynamics(*model_, pin, x.head(nq), v0, Eigen::VectorXd::Zero(nv), contacts_);
  // Static balance h(q, 0) = Sᵀ·u + Jcᵀ·λ, solved for [u; λ] with the least norm.
  const int nr = contacts_.rows();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(nv, nj + nr);
  A.bottomLeftCorner(nj, nj).setIdentity();
  A.rightCols(nr) = pin.Jc.topRows(nr).transpose();
  const Eigen::VectorXd sol = A.completeOrthogonalDecomposition().solve(pin.nle);
  return sol.head(nj);
}

}  // namespace quadmpc::solver
