#include "quadmpc/solver/integrated_euler.hpp"

#include <stdexcept>

#include "quadmpc/solver/integrated_terminal.hpp"
#include "scale_on_support.hpp"

namespace quadmpc::solver {
namespace {

// The step derivatives' full-size temporaries, shared by the knots of one state on a thread.
struct EulerWorkspace {
  Eigen::MatrixXd Jx, Jdx;  // ndx × ndx: the integrate Jacobians (dense path)
  Eigen::MatrixXd ddx_dx;  // ndx × ndx: ∂δ/∂x (dense path), a block product's rows (structured)
  Eigen::MatrixXd ddx_du;  // ndx × (largest nu of the knots reserved)
};

EulerWorkspace& workspaceOf(const IntegratedActionDataEuler& d, const StateAbstract& state) {
  return d.scratch->get<EulerWorkspace>(&state);
}

// A's first nb rows ← B·(those rows), B the leading nb × nb block of J; scratch holds the product.
template <int NB>
void applyLeadingBlock(const Eigen::MatrixXd& J, int nb, Eigen::MatrixXd& A,
                       Eigen::MatrixXd& scratch) {
  auto rows = scratch.leftCols(A.cols()).template topRows<NB>(nb);
  rows.noalias() = J.template topLeftCorner<NB, NB>(nb, nb).lazyProduct(A.template topRows<NB>(nb));
  A.template topRows<NB>(nb) = rows;
}

}  // namespace

IntegratedActionDataEuler::IntegratedActionDataEuler(const IntegratedActionModelEuler& model)
    : ActionDataAbstract(model), differential(model.differential().createData()) {
  const int ndx = model.state().ndx();
  const int nb = model.state().jacobianDenseBlock();
  dx = Eigen::VectorXd::Zero(ndx);
  if (nb <= model.state().nv()) {
    Jx = Eigen::MatrixXd::Zero(nb, nb);
    Jdx = Eigen::MatrixXd::Zero(nb, nb);
  }
  // The differential data works in this knot's scratch (model.reserveScratch reserved its
  // entries there), not in one of its own.
  differential->lendScratch(*scratch);
  constraints = differential->constraints;
}

void IntegratedActionModelEuler::reserveScratch(Scratch& scratch) const {
  const int ndx = state().ndx();
  auto& ws = scratch.reserve<EulerWorkspace>(&state(), [&] {
    auto w = std::make_shared<EulerWorkspace>();
    w->Jx = Eigen::MatrixXd::Zero(ndx, ndx);
    w->Jdx = Eigen::MatrixXd::Zero(ndx, ndx);
    w->ddx_dx = Eigen::MatrixXd::Zero(ndx, ndx);
    return w;
  });
  if (ws.ddx_du.cols() < nu()) ws.ddx_du = Eigen::MatrixXd::Zero(ndx, nu());
  differential_->reserveScratch(scratch);
}

void IntegratedActionModelEuler::lendToDifferential(IntegratedActionDataEuler& d) {
  d.differential->scratch = d.scratch;
}

IntegratedActionModelEuler::IntegratedActionModelEuler(
    std::shared_ptr<const DifferentialActionModelAbstract> differential, double dt)
    : ActionModelAbstract(differential ? differential->statePtr() : nullptr,
                          differential ? differential->nu() : 0),
      differential_(std::move(differential)),
      dt_(0.0) {
  setDt(dt);
}

void IntegratedActionModelEuler::setDt(double dt) {
  if (!(dt >= 0.0)) throw std::invalid_argument("IntegratedActionModelEuler: dt must be >= 0");
  dt_ = dt;
}

void IntegratedActionModelEuler::calc(ActionDataAbstract& data, ConstVectorRef x,
                                      ConstVectorRef u) const {
  auto& d = static_cast<IntegratedActionDataEuler&>(data);
  lendToDifferential(d);
  differential_->calc(*d.differential, x, u);
  step(d, x);
}

// One differential evaluation for both (models such as contact dynamics compute the values
// inside their derivative pass).
void IntegratedActionModelEuler::calcAndDiff(ActionDataAbstract& data, ConstVectorRef x,
                                             ConstVectorRef u) const {
  auto& d = static_cast<IntegratedActionDataEuler&>(data);
  lendToDifferential(d);
  differential_->calcAndDiff(*d.differential, x, u);
  step(d, x);
  stepDerivatives(d, x);
}

void IntegratedActionModelEuler::step(IntegratedActionDataEuler& d, ConstVectorRef x) const {
  const int nv = state().nv();
  const auto& a = d.differential->xout;
  // δ = [(v + a·dt)·dt; a·dt]: the velocity is updated first (symplectic Euler).
  d.dx.tail(nv).noalias() = a * dt_;
  d.dx.head(nv).noalias() = (x.tail(nv) + d.dx.tail(nv)) * dt_;
  state().integrate(x, d.dx, d.xnext);
  d.cost = d.differential->cost * dt_;
}

void IntegratedActionModelEuler::calc(ActionDataAbstract& data, ConstVectorRef x) const {
  auto& d = static_cast<IntegratedActionDataEuler&>(data);
  lendToDifferential(d);
  differential_->calc(*d.differential, x);
  d.dx.setZero();
  d.xnext = x;
  d.cost = d.differential->cost;
}

void IntegratedActionModelEuler::calcDiff(ActionDataAbstract& data, ConstVectorRef x,
                                          ConstVectorRef u) const {
  auto& d = static_cast<IntegratedActionDataEuler&>(data);
  lendToDifferential(d);
  differential_->calcDiff(*d.differential, x, u);
  stepDerivatives(d, x);
}

void IntegratedActionModelEuler::stepDerivatives(IntegratedActionDataEuler& d,
                                                 ConstVectorRef x) const {
  const int nv = state().nv();
  const int nb = state().jacobianDenseBlock();
  const auto& dd = *d.differential;
  const double dt2 = dt_ * dt_;
  if (nb <= nv) {
    structuredStepDerivatives(d, x, nb);
  } else {
    EulerWorkspace& ws = workspaceOf(d, state());
    auto ddx_du = ws.ddx_du.leftCols(nu());
    // ∂δ/∂x: the velocity row block of x enters δ_q directly ([0 I]·dt).
    ws.ddx_dx.topRows(nv).noalias() = dd.Fx * dt2;
    ws.ddx_dx.topRightCorner(nv, nv).diagonal().array() += dt_;
    ws.ddx_dx.bottomRows(nv).noalias() = dd.Fx * dt_;
    ddx_du.topRows(nv).noalias() = dd.Fu * dt2;
    ddx_du.bottomRows(nv).noalias() = dd.Fu * dt_;
    // Fx = Jx + Jδ·∂δ/∂x, Fu = Jδ·∂δ/∂u; the state applies Jδ (Jdx is its scratch space).
    state().Jintegrate(x, d.dx, ws.Jx, ws.Jdx, Jacobian::kFirst);
    state().multiplyJintegrateDx(x, d.dx, ws.ddx_dx, d.Fx, ws.Jdx);
    d.Fx += ws.Jx;
    state().multiplyJintegrateDx(x, d.dx, ddx_du, d.Fu, ws.Jdx);
    d.factors.valid = false;
  }
  // L = l·dt over where the differential model's derivatives can be nonzero.
  detail::scaleOnSupport(dt_, dd.cost_support, dd, d, d.cost_support);
}

// Jx and Jδ are identity outside their leading nb × nb blocks Bx, Bδ, so
//   Fx = Jx + Jδ·[dt²·Ax + [0 dt·I]; dt·Ax],  Fu = Jδ·[dt²·Au; dt·Au]
// only needs Bδ applied to the first nb rows; the same factors describe Fx, Fu to the solver.
void IntegratedActionModelEuler::structuredStepDerivatives(IntegratedActionDataEuler& d,
                                                           ConstVectorRef x, int nb) const {
  const int nv = state().nv();
  const auto& dd = *d.differential;
  const double dt2 = dt_ * dt_;
  EulerWorkspace& ws = workspaceOf(d, state());
  // The blocks of Jx, Jδ that are not identity, which the factors describe.
  state().JintegrateDenseBlocks(x, d.dx, d.Jx, d.Jdx);
  TransitionFactors& f = d.factors;
  f.valid = true;
  f.nb = nb;
  f.c = dt_;
  f.hq = dt2;
  f.hv = dt_;
  f.Jx = &d.Jx;
  f.Jdx = &d.Jdx;
  f.Ax = &dd.Fx;
  f.Au = &dd.Fu;
  if (!d.dense_transitions) return;

  const auto& Bx = d.Jx;
  d.Fx.topRows(nv).noalias() = dd.Fx * dt2;
  d.Fx.topRightCorner(nv, nv).diagonal().array() += dt_;
  d.Fx.bottomRows(nv).noalias() = dd.Fx * dt_;
  d.Fu.topRows(nv).noalias() = dd.Fu * dt2;
  d.Fu.bottomRows(nv).noalias() = dd.Fu * dt_;
  if (nb == 6) {  // a free flyer: fixed-size products that Eigen unrolls
    applyLeadingBlock<6>(d.Jdx, nb, d.Fx, ws.ddx_dx);
    applyLeadingBlock<6>(d.Jdx, nb, d.Fu, ws.ddx_du);
  } else if (nb > 0) {
    applyLeadingBlock<Eigen::Dynamic>(d.Jdx, nb, d.Fx, ws.ddx_dx);
    applyLeadingBlock<Eigen::Dynamic>(d.Jdx, nb, d.Fu, ws.ddx_du);
  }
  d.Fx.topLeftCorner(nb, nb) += Bx;
  d.Fx.diagonal().tail(state().ndx() - nb).array() += 1.0;
}

void IntegratedActionModelEuler::calcDiff(ActionDataAbstract& data, ConstVectorRef x) const {
  auto& d = static_cast<IntegratedActionDataEuler&>(data);
  lendToDifferential(d);
  differential_->calcDiff(*d.differential, x);
  const auto& dd = *d.differential;
  setTerminalDerivatives(d, dd);
  d.cost_support = DerivativeSupport::all(state().ndx());
  d.factors.valid = false;
}

std::shared_ptr<ActionDataAbstract> IntegratedActionModelEuler::createData() const {
  return std::make_shared<IntegratedActionDataEuler>(*this);
}

}  // namespace quadmpc::solver
