#include "quadmpc/solver/solver_ddp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <omp.h>

#include "backward_team.hpp"
#include "quadmpc/solver/dense_kernels.hpp"
#include "scale_on_support.hpp"

namespace quadmpc::solver {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The strict upper triangle of a square A ← the transpose of its lower triangle.
void mirrorLower(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  for (Eigen::Index c = 0; c < n; ++c) {
    for (Eigen::Index r = c + 1; r < n; ++r) A(c, r) = A(r, c);
  }
}

const ShootingProblem& checked(const std::shared_ptr<ShootingProblem>& problem) {
  if (!problem) throw std::invalid_argument("SolverDDP: null problem");
  return *problem;
}

}  // namespace

SolverDDP::SolverDDP(std::shared_ptr<ShootingProblem> problem)
    : problem_(std::move(problem)),
      transition_products_(checked(problem_).ndx(), checked(problem_).nuMax()) {
  const int T = problem_->T();
  const int ndx = problem_->ndx();
  const int nu_max = problem_->nuMax();
  for (int n = 0; n < 10; ++n) alphas_.push_back(std::ldexp(1.0, -n));

  const auto states = static_cast<std::size_t>(T + 1);
  xs_.assign(states, problem_->x0());
  xs_try_.assign(states, problem_->x0());
  fs_.assign(states, Eigen::VectorXd::Zero(ndx));
  dx_.assign(states, Eigen::VectorXd::Zero(ndx));
  Vx_.assign(states, Eigen::VectorXd::Zero(ndx));
  Vxx_.assign(states, Eigen::MatrixXd::Zero(ndx, ndx));
  Vxx_f_.assign(states, Eigen::VectorXd::Zero(ndx));
  for (int t = 0; t < T; ++t) {
    const int nu = problem_->runningModel(t).nu();
    nu_.push_back(nu);
    us_.push_back(Eigen::VectorXd::Zero(nu));
    us_try_.push_back(Eigen::VectorXd::Zero(nu));
    Qu_.push_back(Eigen::VectorXd::Zero(nu));
    k_.push_back(Eigen::VectorXd::Zero(nu));
    Quuk_.push_back(Eigen::VectorXd::Zero(nu));
    Quu_.push_back(Eigen::MatrixXd::Zero(nu, nu));
    Qxu_.push_back(Eigen::MatrixXd::Zero(ndx, nu));
    K_.push_back(Eigen::MatrixXd::Zero(nu, ndx));
  }
  Fxu_ = Eigen::MatrixXd::Zero(ndx, ndx + nu_max);
  W_ = Eigen::MatrixXd::Zero(ndx, ndx + nu_max);
  Quuk_scratch_ = Eigen::VectorXd::Zero(nu_max);
  Quu_factor_ = Eigen::MatrixXd::Zero(nu_max, nu_max);
  Kt_ = Eigen::MatrixXd::Zero(ndx, nu_max);
  dx_scaled_ = Eigen::VectorXd::Zero(ndx);
  const int team = std::clamp(std::max(problem_->threads(), omp_get_num_procs()), 1,
                              detail::kMaxBackwardThreads);
  for (int p = 0; p < team; ++p) {
    backward_scratch_.push_back(std::make_unique<detail::BackwardThreadScratch>(ndx, nu_max));
  }
  backward_barrier_ = std::make_unique<detail::SpinBarrier>();
}

SolverDDP::~SolverDDP() = default;

bool SolverDDP::solve(const std::vector<Eigen::VectorXd>& init_xs,
                      const std::vector<Eigen::VectorXd>& init_us, int maxiter, bool is_feasible,
                      double reg_init) {
  const std::size_t T = us_.size();
  if (!init_xs.empty() && init_xs.size() != T + 1) {
    throw std::invalid_argument("solve: init_xs must be empty or hold T+1 states");
  }
  if (!init_us.empty() && init_us.size() != T) {
    throw std::invalid_argument("solve: init_us must be empty or hold T controls");
  }
  for (std::size_t t = 0; t <= T; ++t) {
    if (init_xs.empty()) {
      xs_[t] = problem_->x0();
    } else {
      if (init_xs[t].size() != xs_[t].size()) throw std::invalid_argument("solve: state size");
      xs_[t] = init_xs[t];
    }
  }
  for (std::size_t t = 0; t < T; ++t) {
    if (init_us.empty()) {
      us_[t].setZero();
    } else {
      if (init_us[t].size() != us_[t].size()) throw std::invalid_argument("solve: control size");
      us_[t] = init_us[t];
    }
  }
  return solveInPlace(maxiter, is_feasible, reg_init);
}

bool SolverDDP::solveInPlace(int maxiter, bool is_feasible, double reg_init) {
  if (maxiter < 0) throw std::invalid_argument("solve: maxiter must be >= 0");
  const auto start = Clock::now();
  timings_ = SolverTimings{};
  gains_valid_ = false;
  const bool dense_transitions = !use_transition_factors;
  if (problem_->denseTransitions() != dense_transitions) {
    problem_->setDenseTransitions(dense_transitions);
  }
  is_feasible_ = is_feasible;
  was_feasible_ = false;
  xreg_ = std::isnan(reg_init) ? reg_min : reg_init;
  ureg_ = xreg_;
  iter_ = 0;
  stop_reason_ = StopReason::kMaxIterations;
  bool recalc = true;
  bool first = true;
  beginSolve();
  while (iter_ < maxiter) {
    bool factorized = false;
    // At most one change of the objective (a constrained solver's outer step) an iteration.
    bool outer_step_taken = false;
    while (!factorized) {
      if (recalc) {
        evaluateDerivatives(first);
        first = false;
        recalc = false;
      }
      const auto t0 = Clock::now();
      factorized = backwardPass();
      gains_valid_ = factorized;
      timings_.backward += secondsSince(t0);
      if (!factorized) {
        increaseRegularization();
        if (xreg_ >= reg_max) {
          stop_reason_ = StopReason::kRegularizationLimit;
          timings_.total = secondsSince(start);
          endSolve();
          return false;
        }
      } else if (!outer_step_taken) {
        const OuterStep outer = afterBackwardPass();
        if (outer == OuterStep::kConverged) {
          stop_reason_ = StopReason::kConverged;
          break;
        }
        if (outer == OuterStep::kObjectiveChanged) {
          outer_step_taken = true;
          factorized = false;
          recalc = first = true;
        }
      }
    }
    if (stop_reason_ == StopReason::kConverged) break;
    recalc = lineSearch();
    if (steplength_ > th_stepdec) decreaseRegularization();
    ++iter_;
    stop_ = 0.0;
    for (const auto& qu : Qu_) stop_ += qu.squaredNorm();
    if (steplength_ <= th_stepinc) {
      increaseRegularization();
      if (xreg_ >= reg_max) {
        stop_reason_ = StopReason::kRegularizationLimit;
        break;
      }
    }
    if (was_feasible_ && stop_ < th_stop) {
      stop_reason_ = StopReason::kConverged;
      break;
    }
  }
  // After an accepted step the knots' data hold calc at the new trajectory: refresh the gaps so
  // gapNorm() describes the trajectory returned, not the one the last iteration started from.
  if (recalc) computeGaps();
  endSolve();
  timings_.total = secondsSince(start);
  return stop_reason_ == StopReason::kConverged;
}

void SolverDDP::evaluateDerivatives(bool first) {
  if (first) {
    if (fused_first_evaluation) {
      const auto t0 = Clock::now();
      cost_ = problem_->calcAndDiff(xs_, us_);
      timings_.calc_diff += secondsSince(t0);
    } else {
      auto t0 = Clock::now();
      cost_ = problem_->calc(xs_, us_);
      timings_.calc += secondsSince(t0);
      t0 = Clock::now();
      problem_->calcDiff(xs_, us_);
      timings_.calc_diff += secondsSince(t0);
    }
  } else {
    // The knots' data already hold calc at xs_/us_: the accepted trial was evaluated there.
    const auto t0 = Clock::now();
    problem_->calcDiff(xs_, us_);
    timings_.calc_diff += secondsSince(t0);
  }
  computeGaps();
}

void SolverDDP::computeGaps() {
  if (is_feasible_) {
    for (auto& f : fs_) f.setZero();
    return;
  }
  const StateAbstract& state = problem_->state();
  state.diff(xs_[0], problem_->x0(), fs_[0]);
  const int T = problem_->T();
  for (int t = 0; t < T; ++t) {
    const auto i = static_cast<std::size_t>(t);
    problem_->runningModel(t).state().diff(xs_[i + 1], problem_->runningData(t).xnext, fs_[i + 1]);
  }
}

double SolverDDP::gapNorm() const {
  double norm = 0.0;
  for (const auto& f : fs_) norm = std::max(norm, f.lpNorm<Eigen::Infinity>());
  return norm;
}

bool SolverDDP::backwardPass() {
  const bool parallel = parallelBackwardActive();
  const auto start = Clock::now();
  const bool ok = parallel ? backwardPassParallel() : backwardPassSerial();
  if (ok && parallel_riccati == ParallelRiccati::kAuto) {
    recordBackwardTime(parallel, secondsSince(start));
  }
  return ok;
}

bool SolverDDP::knotGains(int t) {
  const auto i = static_cast<std::size_t>(t);
  Eigen::MatrixXd& Quu = Quu_[i];
  mirrorLower(Quu);
  if (!std::isnan(ureg_)) Quu.diagonal().array() += ureg_;
  if (!computeGains(t)) return false;
  Quuk_[i].noalias() = Quu * k_[i];
  Quuk_scratch_.head(nu_[i]) = Qu_[i] - Quuk_[i];
  return true;
}

void SolverDDP::updateValueColumns(int t, Eigen::Index first, Eigen::Index end) {
  const auto i = static_cast<std::size_t>(t);
  const Eigen::Index n = end - first, ndx = Vxx_[i].rows();
  // V(δx) = Q(δx, −k − K·δx): the general form stays right when the box QP clamps controls.
  const auto K = K_[i].middleCols(first, n);
  auto Vx = Vx_[i].segment(first, n);
  Vx.noalias() -= K.transpose() * Quuk_scratch_.head(nu_[i]);
  kernels::subtractProduct(Vx, Qxu_[i].middleRows(first, n), k_[i]);
  kernels::subtractProduct(Vxx_[i].block(first, first, ndx - first, n),
                           Qxu_[i].bottomRows(ndx - first), K, kernels::Part::kLower);
}

void SolverDDP::startBackwardPass() {
  const auto last = static_cast<std::size_t>(problem_->T());
  const ActionDataAbstract& dT = problem_->terminalData();
  Vxx_[last] = dT.Lxx;
  Vx_[last] = dT.Lx;
  if (!std::isnan(xreg_)) Vxx_[last].diagonal().array() += xreg_;
  if (!is_feasible_) addGapTerm(last);
}

bool SolverDDP::backwardPassSerial() {
  const int T = problem_->T();
  startBackwardPass();

  for (int t = T - 1; t >= 0; --t) {
    const auto i = static_cast<std::size_t>(t);
    const int nu = nu_[i];
    // Vx starts as Qx and Vxx as Qxx (its lower triangle), formed in place.
    computeQ(t, Vxx_[i + 1], Vx_[i + 1]);
    Eigen::VectorXd& Vx = Vx_[i];
    Eigen::MatrixXd& Vxx = Vxx_[i];
    if (nu > 0) {
      if (!knotGains(t)) return false;
      updateValueColumns(t, 0, static_cast<Eigen::Index>(Vx.size()));
    }
    // Mirror the lower triangle: Vxx is exactly symmetric, and the next knot reads it whole.
    mirrorLower(Vxx);
    if (!std::isnan(xreg_)) Vxx.diagonal().array() += xreg_;
    if (!is_feasible_) addGapTerm(i);
    if (!std::isfinite(Vx.lpNorm<Eigen::Infinity>()) ||
        !std::isfinite(Vxx.lpNorm<Eigen::Infinity>())) {
      return false;
    }
  }
  return true;
}

void SolverDDP::addGapTerm(std::size_t i) {
  Vxx_f_[i].setZero();
  kernels::addProduct(Vxx_f_[i], Vxx_[i], fs_[i]);
  Vx_[i] += Vxx_f_[i];
}

void SolverDDP::computeQ(int t, const Eigen::MatrixXd& Vxx_next, const Eigen::VectorXd& Vx_next) {
  const auto i = static_cast<std::size_t>(t);
  const ActionDataAbstract& d = problem_->runningData(t);
  const int ndx = static_cast<int>(d.Fx.rows());
  const int nu = nu_[i];
  // Only the lower triangles of Qxx and Quu are formed (and read, until they are mirrored).
  if (d.cost_support == DerivativeSupport::all(ndx)) {
    Vxx_[i] = d.Lxx;
    Vx_[i] = d.Lx;
    Qxu_[i] = d.Lxu;
    Quu_[i] = d.Luu;
    Qu_[i] = d.Lu;
  } else {
    // The knot's cost derivatives are zero outside their support: not read from memory there.
    detail::copyOnSupport(d.cost_support, d, Vx_[i], Qu_[i], Vxx_[i], Quu_[i], Qxu_[i]);
  }
  QBlocks Q{Vxx_[i], Qxu_[i], Quu_[i], Vx_[i], Qu_[i]};
  if (use_transition_factors && d.factors.valid) {
    transition_products_.accumulate(d.factors, Vxx_next, Vx_next, Q);
    return;
  }
  const int m = ndx + nu;
  auto Fxu = Fxu_.leftCols(m);
  Fxu.leftCols(ndx) = d.Fx;
  Fxu.rightCols(nu) = d.Fu;
  Q.x.noalias() += d.Fx.transpose() * Vx_next;
  Q.u.noalias() += d.Fu.transpose() * Vx_next;

  // [Fx Fu]ᵀ·V'xx·[Fx Fu] is symmetric: one general product W = V'xx·[Fx Fu], then the blocks
  // kept, the diagonal ones restricted to their lower triangles. (A Cholesky V'xx = LLᵀ with a
  // triangular product and a symmetric rank update has fewer flops but measured no faster with
  // Eigen at these sizes.)
  auto W = W_.leftCols(m);
  W.noalias() = Vxx_next * Fxu;
  Q.xx.triangularView<Eigen::Lower>() += d.Fx.transpose() * W.leftCols(ndx);
  Q.xu.noalias() += d.Fx.transpose() * W.rightCols(nu);
  Q.uu.triangularView<Eigen::Lower>() += d.Fu.transpose() * W.rightCols(nu);
}

bool SolverDDP::computeGains(int t) {
  const auto i = static_cast<std::size_t>(t);
  const int nu = nu_[i];
  // Factorize a copy in place: works for any nu ≤ nu_max.
  auto factor = Quu_factor_.topLeftCorner(nu, nu);
  factor = Quu_[i];
  if (!kernels::choleskyInPlace(factor)) return false;
  // Kᵀ = Qxu·Quu⁻¹ = Qxu·L⁻ᵀ·L⁻¹, solved on the contiguous columns of Kᵀ.
  auto Kt = Kt_.leftCols(nu);
  Kt = Qxu_[i];
  kernels::solveRightCholesky(factor, Kt);
  K_[i] = Kt.transpose();
  k_[i] = Qu_[i];
  kernels::solveCholesky(factor, k_[i]);
  return true;
}

bool SolverDDP::tryStep(double alpha, double& dV) {
  const auto t0 = Clock::now();
  const bool ok = forwardPass(alpha);
  timings_.forward += secondsSince(t0);
  dV = cost_ - cost_try_;
  return ok;
}

bool SolverDDP::forwardPass(double alpha) {
  const int T = problem_->T();
  const StateAbstract& state = problem_->state();
  cost_try_ = 0.0;
  xs_try_[0] = problem_->x0();
  for (int t = 0; t < T; ++t) {
    const auto i = static_cast<std::size_t>(t);
    const ActionModelAbstract& m = problem_->runningModel(t);
    ActionDataAbstract& d = problem_->runningData(t);
    state.diff(xs_[i], xs_try_[i], dx_[i]);
    us_try_[i] = us_[i];
    us_try_[i].noalias() -= alpha * k_[i];
    us_try_[i].noalias() -= K_[i] * dx_[i];
    m.calc(d, xs_try_[i], us_try_[i]);
    xs_try_[i + 1] = d.xnext;
    cost_try_ += d.cost;
    if (!std::isfinite(cost_try_) || !std::isfinite(d.xnext.lpNorm<Eigen::Infinity>())) {
      return false;
    }
  }
  problem_->terminalModel().calc(problem_->terminalData(), xs_try_.back());
  cost_try_ += problem_->terminalData().cost;
  return std::isfinite(cost_try_);
}

void SolverDDP::acceptTrial(bool feasible) {
  // Swapping the vectors exchanges their buffers: no copy and no allocation.
  xs_.swap(xs_try_);
  us_.swap(us_try_);
  cost_ = cost_try_;
  is_feasible_ = feasible;
}

bool SolverDDP::lineSearch() {
  d0_ = 0.0;
  d1_ = 0.0;
  for (std::size_t t = 0; t < k_.size(); ++t) {
    d0_ += Qu_[t].dot(k_[t]);
    d1_ -= k_[t].dot(Quuk_[t]);
  }
  for (const double alpha : alphas_) {
    steplength_ = alpha;
    double dV = 0.0;
    if (!tryStep(alpha, dV)) continue;
    const double dV_expected = alpha * (d0_ + 0.5 * alpha * d1_);
    if (dV_expected >= 0.0 &&
        (std::abs(d0_) < th_grad || !is_feasible_ || dV > th_acceptstep * dV_expected)) {
      was_feasible_ = is_feasible_;
      acceptTrial(true);  // the rollout is dynamically feasible by construction
      return true;
    }
  }
  return false;
}

void SolverDDP::increaseRegularization() {
  xreg_ = std::min(xreg_ * reg_factor, reg_max);
  ureg_ = xreg_;
}

void SolverDDP::decreaseRegularization() {
  xreg_ = std::max(xreg_ / reg_factor, reg_min);
  ureg_ = xreg_;
}

}  // namespace quadmpc::solver
