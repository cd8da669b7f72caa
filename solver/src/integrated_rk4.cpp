#include "quadmpc/solver/integrated_rk4.hpp"

#include <stdexcept>

#include "quadmpc/solver/integrated_terminal.hpp"

namespace quadmpc::solver {

namespace {

// Stage offsets (as fractions of dt) from x to xᵢ, and the stage weights of the final step.
constexpr std::array<double, 4> kOffset{0.0, 0.5, 0.5, 1.0};
constexpr std::array<double, 4> kWeight{1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0};

}  // namespace

IntegratedActionDataRK4::IntegratedActionDataRK4(const IntegratedActionModelRK4& model)
    : ActionDataAbstract(model) {
  const int nx = model.state().nx();
  const int ndx = model.state().ndx();
  const int nu = model.nu();
  for (std::size_t i = 0; i < 4; ++i) {
    differential[i] = model.differential().createData();
    xs[i] = Eigen::VectorXd::Zero(nx);
    ks[i] = Eigen::VectorXd::Zero(ndx);
    dx_dx[i] = Eigen::MatrixXd::Zero(ndx, ndx);
    dx_du[i] = Eigen::MatrixXd::Zero(ndx, nu);
    dk_dx[i] = Eigen::MatrixXd::Zero(ndx, ndx);
    dk_du[i] = Eigen::MatrixXd::Zero(ndx, nu);
  }
  step = Eigen::VectorXd::Zero(ndx);
  Jx = Eigen::MatrixXd::Zero(ndx, ndx);
  Jdx = Eigen::MatrixXd::Zero(ndx, ndx);
  tmp_xx = Eigen::MatrixXd::Zero(ndx, ndx);
  tmp_xu = Eigen::MatrixXd::Zero(ndx, nu);
  // The stages work in this knot's scratch (model.reserveScratch reserved their entries).
  if (scratch) {
    for (auto& stage : differential) stage->lendScratch(*scratch);
  }
}

void IntegratedActionModelRK4::reserveScratch(Scratch& scratch) const {
  differential_->reserveScratch(scratch);
}

void IntegratedActionModelRK4::lendToStages(IntegratedActionDataRK4& d) {
  if (!d.scratch) return;
  for (auto& stage : d.differential) stage->scratch = d.scratch;
}

IntegratedActionModelRK4::IntegratedActionModelRK4(
    std::shared_ptr<const DifferentialActionModelAbstract> differential, double dt)
    : ActionModelAbstract(differential ? differential->statePtr() : nullptr,
                          differential ? differential->nu() : 0),
      differential_(std::move(differential)),
      dt_(dt) {
  if (!(dt >= 0.0)) throw std::invalid_argument("IntegratedActionModelRK4: dt must be >= 0");
}

void IntegratedActionModelRK4::calc(ActionDataAbstract& data, ConstVectorRef x,
                                    ConstVectorRef u) const {
  auto& d = static_cast<IntegratedActionDataRK4&>(data);
  lendToStages(d);
  const int nv = state().nv();
  d.cost = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (i == 0) {
      d.xs[0] = x;
    } else {
      d.step.noalias() = (kOffset[i] * dt_) * d.ks[i - 1];
      state().integrate(x, d.step, d.xs[i]);
    }
    auto& dd = *d.differential[i];
    differential_->calc(dd, d.xs[i], u);
    d.ks[i].head(nv) = d.xs[i].tail(nv);
    d.ks[i].tail(nv) = dd.xout;
    d.cost += kWeight[i] * dt_ * dd.cost;
  }
  d.step.setZero();
  for (std::size_t i = 0; i < 4; ++i) d.step.noalias() += (kWeight[i] * dt_) * d.ks[i];
  state().integrate(x, d.step, d.xnext);
}

void IntegratedActionModelRK4::calc(ActionDataAbstract& data, ConstVectorRef x) const {
  auto& d = static_cast<IntegratedActionDataRK4&>(data);
  lendToStages(d);
  differential_->calc(*d.differential[0], x);
  d.xnext = x;
  d.cost = d.differential[0]->cost;
}

void IntegratedActionModelRK4::calcDiff(ActionDataAbstract& data, ConstVectorRef x,
                                        ConstVectorRef u) const {
  auto& d = static_cast<IntegratedActionDataRK4&>(data);
  lendToStages(d);
  const int nv = state().nv();
  d.Lx.setZero();
  d.Lu.setZero();
  d.Lxx.setZero();
  d.Luu.setZero();
  d.Lxu.setZero();
  for (std::size_t i = 0; i < 4; ++i) {
    // ∂xᵢ/∂x and ∂xᵢ/∂u through xᵢ = x ⊕ cᵢ·dt·kᵢ₋₁.
    if (i == 0) {
      d.dx_dx[0].setIdentity();
      d.dx_du[0].setZero();
    } else {
      const double c = kOffset[i] * dt_;
      d.step.noalias() = c * d.ks[i - 1];
      state().Jintegrate(x, d.step, d.Jx, d.Jdx);
      d.dx_dx[i] = d.Jx;
      d.dx_dx[i].noalias() += c * (d.Jdx * d.dk_dx[i - 1]);
      d.dx_du[i].noalias() = c * (d.Jdx * d.dk_du[i - 1]);
    }
    auto& dd = *d.differential[i];
    differential_->calcDiff(dd, d.xs[i], u);
    // kᵢ = [v; a]: ∂kᵢ/∂xᵢ = [[0 I]; Fa_x], ∂kᵢ/∂u = [0; Fa_u].
    d.dk_dx[i].topRows(nv) = d.dx_dx[i].bottomRows(nv);
    d.dk_dx[i].bottomRows(nv).noalias() = dd.Fx * d.dx_dx[i];
    d.dk_du[i].topRows(nv) = d.dx_du[i].bottomRows(nv);
    d.dk_du[i].bottomRows(nv) = dd.Fu;
    d.dk_du[i].bottomRows(nv).noalias() += dd.Fx * d.dx_du[i];

    // Cost: wᵢ·dt·lᵢ(xᵢ(x, u), u) with the Gauss-Newton Hessian.
    const double w = kWeight[i] * dt_;
    const auto& X = d.dx_dx[i];
    const auto& U = d.dx_du[i];
    d.Lx.noalias() += w * (X.transpose() * dd.Lx);
    d.Lu.noalias() += w * (U.transpose() * dd.Lx);
    d.Lu.noalias() += w * dd.Lu;
    d.tmp_xx.noalias() = dd.Lxx * X;
    d.tmp_xu.noalias() = dd.Lxx * U;
    d.tmp_xu.noalias() += dd.Lxu;
    d.Lxx.noalias() += w * (X.transpose() * d.tmp_xx);
    d.Lxu.noalias() += w * (X.transpose() * d.tmp_xu);
    d.Luu.noalias() += w * (U.transpose() * d.tmp_xu);
    d.Luu.noalias() += w * (dd.Lxu.transpose() * U);
    d.Luu.noalias() += w * dd.Luu;
  }
  d.step.setZero();
  for (std::size_t i = 0; i < 4; ++i) d.step.noalias() += (kWeight[i] * dt_) * d.ks[i];
  state().Jintegrate(x, d.step, d.Jx, d.Jdx);
  d.tmp_xx.setZero();
  d.tmp_xu.setZero();
  for (std::size_t i = 0; i < 4; ++i) {
    d.tmp_xx.noalias() += (kWeight[i] * dt_) * d.dk_dx[i];
    d.tmp_xu.noalias() += (kWeight[i] * dt_) * d.dk_du[i];
  }
  d.Fx = d.Jx;
  d.Fx.noalias() += d.Jdx * d.tmp_xx;
  d.Fu.noalias() = d.Jdx * d.tmp_xu;
}

void IntegratedActionModelRK4::calcDiff(ActionDataAbstract& data, ConstVectorRef x) const {
  auto& d = static_cast<IntegratedActionDataRK4&>(data);
  lendToStages(d);
  auto& dd = *d.differential[0];
  differential_->calcDiff(dd, x);
  setTerminalDerivatives(d, dd);
}

std::shared_ptr<ActionDataAbstract> IntegratedActionModelRK4::createData() const {
  return std::make_shared<IntegratedActionDataRK4>(*this);
}

}  // namespace quadmpc::solver
