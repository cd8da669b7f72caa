#include "quadmpc/solver/solver_proxddp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "quadmpc/solver/activation_augmented_lagrangian.hpp"
#include "quadmpc/solver/constraint_report.hpp"

namespace quadmpc::solver {

SolverProxDDP::SolverProxDDP(std::shared_ptr<ShootingProblem> problem)
    : SolverBoxFDDP(std::move(problem)) {
  // Convergence is the outer loop's decision (afterBackwardPass): a small gradient of the
  // augmented Lagrangian alone does not mean the multipliers are right.
  th_stop = 0.0;
  weight_used_.assign(static_cast<std::size_t>(problem_->T()) + 1, 0.0);
  log_.reserve(log_capacity);
  resetMultipliers();
}

const ActionDataAbstract& SolverProxDDP::knotData(int k) const {
  return k < problem_->T() ? problem_->runningData(k) : problem_->terminalData();
}

double SolverProxDDP::knotWeight(int k) const {
  if (k == problem_->T()) return 1.0;  // a terminal knot's cost is not integrated
  const double w = problem_->runningModel(k).constraintWeight();
  // A zero-length knot (dt = 0) weighs its terms by nothing; give it the plain μ.
  return w > 0.0 ? w : 1.0;
}

void SolverProxDDP::resetMultipliers() {
  for (int k = 0; k <= problem_->T(); ++k) {
    for (ConstraintData* c : knotData(k).constraints) c->estimate.setZero();
  }
  mu_ = std::clamp(mu_init, mu_min, mu_max);
  restartTolerances();
  pushPenalty();
}

void SolverProxDDP::setMu(double mu) {
  if (!(mu > 0.0)) throw std::invalid_argument("SolverProxDDP::setMu: mu must be > 0");
  mu_ = std::clamp(mu, mu_min, mu_max);
  restartTolerances();
  pushPenalty();
}

void SolverProxDDP::restartTolerances() {
  const double m = mu_ * bcl_reference;
  eta_ = std::max(primal_tolerance, std::pow(m, prim_alpha));
  omega_ = std::max(dual_tolerance, std::pow(m, dual_alpha));
}

void SolverProxDDP::pushPenalty() {
  for (int k = 0; k <= problem_->T(); ++k) {
    const double w = knotWeight(k);
    double& used = weight_used_[static_cast<std::size_t>(k)];
    // Keep the KKT multipliers w·ν_e when the knot's weight changed (a new dt).
    const double rescale = used > 0.0 ? used / w : 1.0;
    used = w;
    for (ConstraintData* c : knotData(k).constraints) {
      if (rescale != 1.0) c->estimate *= rescale;
      // Not scaled by w: a running knot weighs its constraint terms by dt like its costs, so at
      // μ = 1 and ν_e = 0 the merit is the penalized cost FDDP minimizes. (Scaled by w, every
      // knot's penalty would be 1/dt times the cost's own: 100 times the weights at dt = 0.01,
      // and the q12 MPC diverged.)
      c->mu = mu_ * c->mu_default;
    }
  }
}

void SolverProxDDP::shiftMultipliers(int knots) {
  const int T = problem_->T();
  if (knots <= 0 || T == 0) return;
  auto copy = [&](int from, int to) {
    const auto& src = knotData(from).constraints;
    const auto& dst = knotData(to).constraints;
    bool same = src.size() == dst.size();
    for (std::size_t i = 0; same && i < src.size(); ++i) {
      same = src[i]->estimate.size() == dst[i]->estimate.size();
    }
    for (std::size_t i = 0; i < dst.size(); ++i) {
      if (same) {
        dst[i]->estimate = src[i]->estimate;
      } else {
        dst[i]->estimate.setZero();
      }
    }
    weight_used_[static_cast<std::size_t>(to)] = weight_used_[static_cast<std::size_t>(from)];
  };
  const int kept = std::max(T - knots, 0);
  for (int k = 0; k < kept; ++k) copy(k + knots, k);
  // The freed tail repeats the last running knot's estimates (now at kept − 1, or still at
  // T − 1 when everything moved out).
  const int last = kept > 0 ? kept - 1 : T - 1;
  for (int k = kept; k < T; ++k) {
    if (k != last) copy(last, k);
  }
}

void SolverProxDDP::multipliers(int k, Eigen::VectorXd& out) const {
  if (k < 0 || k > problem_->T()) throw std::out_of_range("SolverProxDDP::multipliers: knot");
  const auto& cs = knotData(k).constraints;
  Eigen::Index n = 0;
  for (const ConstraintData* c : cs) n += c->Ar.size();
  if (out.size() != n) out.resize(n);
  const double w = knotWeight(k);
  n = 0;
  for (const ConstraintData* c : cs) {
    out.segment(n, c->Ar.size()) = w * c->Ar;
    n += c->Ar.size();
  }
}

void SolverProxDDP::evaluateDerivatives(bool first) {
  SolverBoxFDDP::evaluateDerivatives(first);
  computeConstraintStats();
}

void SolverProxDDP::computeConstraintStats() {
  double terms = 0.0;
  for (int k = 0; k <= problem_->T(); ++k) {
    const double w = k < problem_->T() ? problem_->runningModel(k).constraintWeight() : 1.0;
    for (const ConstraintData* c : knotData(k).constraints) terms += w * c->a;
  }
  primal_infeasibility_ = maxConstraintViolation(*problem_);
  true_cost_ = cost_ - terms;
  data_at_current_point_ = true;
}

void SolverProxDDP::beginSolve() {
  log_.clear();
  pushPenalty();
}

SolverDDP::OuterStep SolverProxDDP::afterBackwardPass() {
  double dual = 0.0;
  for (const auto& qu : Qu_) {
    if (qu.size() > 0) dual = std::max(dual, qu.lpNorm<Eigen::Infinity>());
  }
  dual_infeasibility_ = dual;
  const double gaps = gapNorm();
  if (log_.size() < log_capacity) {
    log_.push_back(
        ProxIterate{iter_, true_cost_, cost_, primal_infeasibility_, dual, gaps, mu_, 0.0, false});
  }
  const bool closed = gaps <= primal_tolerance;
  if (closed && primal_infeasibility_ <= primal_tolerance && dual <= dual_tolerance) {
    return OuterStep::kConverged;
  }
  // The inner problem is solved well enough for an outer step. In the MPC form the step waits
  // for the end of the solve: taken here it would cost the budget a second evaluation.
  if (update_multipliers_at_exit || !(closed && dual <= omega_)) return OuterStep::kNone;
  outerStep();
  if (!log_.empty()) log_.back().multipliers_updated = true;
  return OuterStep::kObjectiveChanged;
}

void SolverProxDDP::outerStep() {
  if (primal_infeasibility_ <= eta_) {
    for (int k = 0; k <= problem_->T(); ++k) {
      for (ConstraintData* c : knotData(k).constraints) c->estimate = c->Ar;
    }
    const double m = mu_ * bcl_reference;
    eta_ = std::max(primal_tolerance, eta_ * std::pow(m, prim_beta));
    omega_ = std::max(dual_tolerance, omega_ * std::pow(m, dual_beta));
  } else {
    mu_ = std::max(mu_min, mu_ * mu_update_factor);
    restartTolerances();
  }
  pushPenalty();
}

bool SolverProxDDP::lineSearch() {
  const bool accepted = SolverBoxFDDP::lineSearch();
  if (accepted) {
    // The accepted trial's evaluation is the new point's.
    computeConstraintStats();
  } else {
    // The knots hold the last rejected trial's values now.
    data_at_current_point_ = false;
  }
  if (!log_.empty()) log_.back().step_length = accepted ? steplength_ : 0.0;
  return accepted;
}

void SolverProxDDP::endSolve() {
  // The MPC form: after the fixed budget, ν_e ← ν̂ on what was reached (where the knots' values
  // describe the returned trajectory), with μ kept. The proximal method of multipliers
  // converges at a fixed μ, and across solves the BCL rule would only ever lower it: a plan of
  // 1–3 iterations rarely meets its η, and μ at its floor made the q12 trot's plans diverge
  // (violations of 1e11 within a second). The cap keeps a row nothing can satisfy (a state-only
  // limit the measured first state already breaks) from winding its multiplier up.
  if (!update_multipliers_at_exit || !data_at_current_point_ || !std::isfinite(cost_)) return;
  const double beta = multiplier_step;
  for (int k = 0; k <= problem_->T(); ++k) {
    const double cap = multiplier_limit / knotWeight(k);  // in the activation's units
    for (ConstraintData* c : knotData(k).constraints) {
      c->estimate = ((1.0 - beta) * c->estimate + beta * c->Ar).cwiseMax(-cap).cwiseMin(cap);
    }
  }
  ++multiplier_updates_;
}

}  // namespace quadmpc::solver
