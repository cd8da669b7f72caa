#pragma once
// DDP in Gauss-Newton (iLQR) form on a ShootingProblem, with Crocoddyl's semantics:
// Levenberg-Marquardt regularization of Quu and Vxx, a backtracking line search over
// α ∈ {1, ½, …, 2⁻⁹}, and a full nonlinear rollout from x0 in the forward pass.
//
// Sign convention (Crocoddyl's): the control law is u = ū − α·k − K·(x ⊖ x̄) with
// k = Quu⁻¹·Qu (nu) and K = Quu⁻¹·Qux (nu × ndx). Here x ⊖ x̄ = state.diff(x̄, x).
//
// All buffers are sized in the constructor; solve() does not allocate.
#include <limits>
#include <memory>
#include <vector>

#include "quadmpc/solver/shooting_problem.hpp"
#include "quadmpc/solver/transition_products.hpp"

namespace quadmpc::solver {

namespace detail {
class SpinBarrier;
struct BackwardThreadScratch;
inline constexpr int kMaxBackwardThreads = 32;
}  // namespace detail

// Whether the backward pass runs on the problem's threads (ShootingProblem::setThreads), each
// knot's Riccati step split by columns among them (solver_ddp_parallel_backward.cpp).
enum class ParallelRiccati { kOff, kOn, kAuto };

// Wall time spent in each phase during the last solve, in seconds.
struct SolverTimings {
  double calc = 0.0;       // problem calc of the initial guess
  double calc_diff = 0.0;  // problem calcDiff (all knots)
  double backward = 0.0;   // backward passes, including retries after a failed factorization
  double forward = 0.0;    // forward passes (each includes the knots' calc) of the line search
  double total = 0.0;
};

enum class StopReason {
  kNotRun,
  kConverged,           // stopping criterion below threshold on a feasible trajectory
  kMaxIterations,       // fixed-iteration mode: returned what it had
  kRegularizationLimit  // regularization saturated: the problem looks ill-posed here
};

class SolverDDP {
 public:
  explicit SolverDDP(std::shared_ptr<ShootingProblem> problem);
  virtual ~SolverDDP();
  SolverDDP(const SolverDDP&) = delete;
  SolverDDP& operator=(const SolverDDP&) = delete;

  static constexpr double kNoReg = std::numeric_limits<double>::quiet_NaN();

  // Copies the initial guess (empty xs: x0 at every knot; empty us: zeros) and iterates at most
  // maxiter times. Returns true when converged. Throws std::invalid_argument on wrong sizes.
  bool solve(const std::vector<Eigen::VectorXd>& init_xs,
             const std::vector<Eigen::VectorXd>& init_us, int maxiter, bool is_feasible = false,
             double reg_init = kNoReg);
  // Iterates from the trajectory currently held in xs()/us() (e.g. after an in-place warm start).
  // Allocation-free.
  bool solveInPlace(int maxiter, bool is_feasible = false, double reg_init = kNoReg);

  // Trajectory and policy.
  const std::vector<Eigen::VectorXd>& xs() const { return xs_; }
  const std::vector<Eigen::VectorXd>& us() const { return us_; }
  std::vector<Eigen::VectorXd>& mutableXs() { return xs_; }
  std::vector<Eigen::VectorXd>& mutableUs() { return us_; }
  const std::vector<Eigen::VectorXd>& k() const { return k_; }
  const std::vector<Eigen::MatrixXd>& K() const { return K_; }
  const std::vector<Eigen::VectorXd>& Vx() const { return Vx_; }
  const std::vector<Eigen::MatrixXd>& Vxx() const { return Vxx_; }
  const std::vector<Eigen::VectorXd>& Qu() const { return Qu_; }
  const std::vector<Eigen::VectorXd>& gaps() const { return fs_; }

  // Outcome of the last solve.
  double cost() const { return cost_; }
  double stop() const { return stop_; }
  int iterations() const { return iter_; }
  double stepLength() const { return steplength_; }
  double xReg() const { return xreg_; }
  double uReg() const { return ureg_; }
  bool isFeasible() const { return is_feasible_; }
  StopReason stopReason() const { return stop_reason_; }
  // Whether k and K come from a completed backward pass. A solve that stopped because no
  // regularization made Quu positive definite (kRegularizationLimit before any step) leaves
  // them half overwritten by the failed attempts: xs, us are then the guess and the gains
  // must not be used.
  bool gainsValid() const { return gains_valid_; }
  const SolverTimings& timings() const { return timings_; }
  // max over knots of ‖f̄ₖ‖∞ of the returned trajectory (including the initial-state gap
  // f̄₀ = x0 ⊖ x̄₀). Zero by construction once the trajectory is feasible (after a full step, or
  // when the guess was declared feasible).
  double gapNorm() const;

  ShootingProblem& problem() const { return *problem_; }

  // Parameters (Crocoddyl's defaults).
  double reg_min = 1e-9;
  double reg_max = 1e9;
  double reg_factor = 10.0;
  double th_stop = 1e-9;
  double th_grad = 1e-12;
  double th_acceptstep = 0.1;
  double th_stepdec = 0.5;   // a step longer than this decreases the regularization
  double th_stepinc = 0.01;  // a step this short increases it
  // Evaluate the initial guess with the models' fused calcAndDiff (its time counts as calc_diff).
  bool fused_first_evaluation = false;
  // Use the knots' factored transition Jacobians (TransitionFactors) in the backward pass when
  // they provide them; false forces the dense [Fx Fu] products (same result to rounding). While
  // on, a solve asks the problem for the factors alone (ShootingProblem::setDenseTransitions):
  // the knots' dense Fx, Fu are then not formed where factors describe them.
  bool use_transition_factors = true;
  // The parallel backward pass: the same gains and value function as the serial one (bit for
  // bit on factored Jacobians, to rounding on dense ones). kAuto, when the problem has several
  // threads and ndx ≥ auto_parallel_min_ndx, times the first passes both ways and keeps the
  // faster: whether splitting a knot across cores pays depends on how fast the cores exchange a
  // cache line, which differs between machines (and between a VM's placements). The team is at
  // most the problem's threads and the processors this solver was built on (its work space is
  // sized then).
  ParallelRiccati parallel_riccati = ParallelRiccati::kOff;
  int auto_parallel_min_ndx = 16;
  // Whether the next backward pass runs in parallel.
  bool parallelBackwardActive() const;
  // kAuto's outcome: kOn or kOff once measured, kAuto while measuring (or when off by setting).
  ParallelRiccati parallelRiccatiChoice() const;
  // The medians kAuto compared, in seconds (0 until measured).
  double serialBackwardMedian() const;
  double parallelBackwardMedian() const;

 protected:
  // One direction + line search; sets steplength_ and returns true when a step was accepted.
  virtual bool lineSearch();
  // Solves the local box-free or box-constrained QP of knot t (gains k_[t], K_[t]).
  virtual bool computeGains(int t);
  // Trial rollout with step α; fills xs_try_, us_try_, cost_try_. False on NaN/inf.
  virtual bool forwardPass(double alpha);

  // Hooks of constrained solvers (SolverProxDDP); the defaults do nothing.
  enum class OuterStep {
    kNone,              // go on with the line search
    kObjectiveChanged,  // the objective changed at the current point: evaluate and factor again
    kConverged          // stop here
  };
  virtual void beginSolve() {}
  // After each successful backward pass, before the line search.
  virtual OuterStep afterBackwardPass() { return OuterStep::kNone; }
  virtual void endSolve() {}
  // Evaluates the knots at xs_/us_ (calc too when first: otherwise the accepted trial's values
  // are there already) and the gaps.
  virtual void evaluateDerivatives(bool first);

  bool tryStep(double alpha, double& dV);
  void acceptTrial(bool feasible);
  bool backwardPass();
  bool backwardPassSerial();
  // The value function at the terminal knot, where both passes start.
  void startBackwardPass();
  // Knot t's gains from its Q (computeGains on the mirrored, regularized Quu), Quu·k, and the
  // gradient Qu − Quu·k in Quuk_scratch_; then the value update Vx −= Kᵀ·(Qu − Quu·k) + Qxu·k,
  // Vxx −= Qxu·K (lower triangle) on the state columns [first, end). Shared by both passes.
  bool knotGains(int t);
  void updateValueColumns(int t, Eigen::Index first, Eigen::Index end);
  bool backwardPassParallel();
  void recordBackwardTime(bool parallel, double seconds);
  // The local model of knot t where the backward pass reads it: Qxx (lower triangle) into
  // Vxx_[t], Qx into Vx_[t], and Qxu_[t], Quu_[t] (lower triangle), Qu_[t].
  void computeQ(int t, const Eigen::MatrixXd& Vxx_next, const Eigen::VectorXd& Vx_next);
  // Vxx_f_[i] = Vxx·f̄ and the gap correction Vx += Vxx·f̄ of knot i (Vxx final).
  void addGapTerm(std::size_t i);
  void computeGaps();
  void increaseRegularization();
  void decreaseRegularization();

  std::shared_ptr<ShootingProblem> problem_;
  std::vector<double> alphas_;
  std::vector<int> nu_;

  std::vector<Eigen::VectorXd> xs_, us_, xs_try_, us_try_;
  std::vector<Eigen::VectorXd> fs_;  // gaps, T+1
  std::vector<Eigen::VectorXd> dx_;  // x_try ⊖ x̄ per knot, T+1
  std::vector<Eigen::VectorXd> Vx_;  // gap-corrected value gradient Vx + Vxx·f̄, T+1
  std::vector<Eigen::MatrixXd> Vxx_;
  // Vxx·f̄ per knot (T+1), formed while Vxx is hot in the backward pass: the gap correction of
  // Vx adds it, and FDDP's expected improvement needs only these vectors (Vxx being symmetric,
  // f̄ᵀ·Vxx·δx = (Vxx·f̄)·δx) instead of rereading every knot's Vxx from memory per trial.
  std::vector<Eigen::VectorXd> Vxx_f_;
  std::vector<Eigen::VectorXd> Qu_, k_, Quuk_;
  std::vector<Eigen::MatrixXd> Quu_, Qxu_, K_;
  Eigen::MatrixXd Quu_factor_;
  Eigen::MatrixXd Kt_;  // Kᵀ while it is solved for (ndx × nu_max)
  // Backward-pass work space of the dense path: [Fx Fu] and V'xx·[Fx Fu]; Qu − Quu·k.
  Eigen::MatrixXd Fxu_, W_;
  Eigen::VectorXd Quuk_scratch_;
  TransitionProducts transition_products_;  // the same products from factored Jacobians
  Eigen::VectorXd dx_scaled_;               // scratch for (α − 1)·f̄
  // The parallel backward pass's threads: their work spaces and their meeting point.
  std::vector<std::unique_ptr<detail::BackwardThreadScratch>> backward_scratch_;
  std::unique_ptr<detail::SpinBarrier> backward_barrier_;
  // ParallelRiccati::kAuto's measurement: the first passes alternate between the serial and the
  // parallel pass, then the faster (by median) is kept.
  struct RiccatiTrial {
    static constexpr int kPasses = 8;  // of each kind
    double serial[kPasses] = {};
    double parallel[kPasses] = {};
    int serial_count = 0;
    int parallel_count = 0;
    int choice = -1;  // -1: measuring, 0: serial, 1: parallel
  } riccati_trial_;

  double cost_ = 0.0;
  double cost_try_ = 0.0;
  double stop_ = 0.0;
  double steplength_ = 1.0;
  double xreg_ = 1e-9;
  double ureg_ = 1e-9;
  double d0_ = 0.0;  // expected-improvement coefficients: ΔV(α) = α·(d0 + ½α·d1)
  double d1_ = 0.0;
  int iter_ = 0;
  bool is_feasible_ = false;
  bool was_feasible_ = false;
  bool gains_valid_ = false;
  StopReason stop_reason_ = StopReason::kNotRun;
  SolverTimings timings_;
};

}  // namespace quadmpc::solver
