#include "quadmpc/solver/solver_fddp.hpp"

#include <cmath>

namespace quadmpc::solver {

void SolverFDDP::updateExpectedImprovement() {
  dg_ = 0.0;
  dq_ = 0.0;
  const std::size_t last = fs_.size() - 1;
  if (!is_feasible_) {
    dg_ -= Vx_[last].dot(fs_[last]);
    dq_ += fs_[last].dot(Vxx_f_[last]);
  }
  for (std::size_t t = 0; t < k_.size(); ++t) {
    dg_ += Qu_[t].dot(k_[t]);
    dq_ -= k_[t].dot(Quuk_[t]);
    if (!is_feasible_) {
      dg_ -= Vx_[t].dot(fs_[t]);
      dq_ += fs_[t].dot(Vxx_f_[t]);
    }
  }
}

void SolverFDDP::expectedImprovement() {
  double dv = 0.0;
  if (!is_feasible_) {
    // dx_ holds x̂ ⊖ x̄ from the trial; the gap terms use its negative, x̄ ⊖ x̂.
    const StateAbstract& state = problem_->state();
    for (std::size_t t = 0; t < fs_.size(); ++t) {
      state.diff(xs_try_[t], xs_[t], dx_[t]);
      dv -= Vxx_f_[t].dot(dx_[t]);
    }
  }
  d0_ = dg_ + dv;
  d1_ = dq_ - 2.0 * dv;
}

bool SolverFDDP::lineSearch() {
  updateExpectedImprovement();
  for (const double alpha : alphas_) {
    steplength_ = alpha;
    double dV = 0.0;
    if (!tryStep(alpha, dV)) continue;
    expectedImprovement();
    const double dV_expected = alpha * (d0_ + 0.5 * alpha * d1_);
    const bool accept = dV_expected > 0.0
                            ? (std::abs(d0_) < th_grad || dV > th_acceptstep * dV_expected)
                            // Closing gaps may cost something: allow a bounded increase.
                            : (std::abs(d0_) < th_grad || dV > th_acceptnegstep * dV_expected);
    if (accept) {
      was_feasible_ = is_feasible_;
      acceptTrial(was_feasible_ || alpha == 1.0);
      return true;
    }
  }
  return false;
}

bool SolverFDDP::forwardPass(double alpha) {
  return gapRollout(alpha, false);
}

bool SolverFDDP::gapRollout(double alpha, bool clamp_controls) {
  const int T = problem_->T();
  const StateAbstract& state = problem_->state();
  const bool close_gaps = is_feasible_ || alpha == 1.0;
  cost_try_ = 0.0;
  // x̂ₖ = (rolled-out state) ⊕ (α − 1)·f̄ₖ, starting from x0.
  auto place = [&](std::size_t i, const Eigen::VectorXd& rolled) {
    if (close_gaps) {
      xs_try_[i] = rolled;
    } else {
      dx_scaled_.noalias() = (alpha - 1.0) * fs_[i];
      state.integrate(rolled, dx_scaled_, xs_try_[i]);
    }
  };
  place(0, problem_->x0());
  for (int t = 0; t < T; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const ActionModelAbstract& m = problem_->runningModel(t);
    ActionDataAbstract& d = problem_->runningData(t);
    state.diff(xs_[i], xs_try_[i], dx_[i]);
    us_try_[i] = us_[i];
    us_try_[i].noalias() -= alpha * k_[i];
    us_try_[i].noalias() -= K_[i] * dx_[i];
    if (clamp_controls && m.hasControlLimits()) {
      us_try_[i] = us_try_[i].cwiseMax(m.controlLowerBound()).cwiseMin(m.controlUpperBound());
    }
    m.calc(d, xs_try_[i], us_try_[i]);
    cost_try_ += d.cost;
    if (!std::isfinite(cost_try_) || !std::isfinite(d.xnext.lpNorm<Eigen::Infinity>())) {
      return false;
    }
    place(i + 1, d.xnext);
  }
  problem_->terminalModel().calc(problem_->terminalData(), xs_try_.back());
  cost_try_ += problem_->terminalData().cost;
  return std::isfinite(cost_try_);
}

}  // namespace quadmpc::solver
