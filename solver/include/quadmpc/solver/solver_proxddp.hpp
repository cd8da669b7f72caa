#pragma once
// Constrained DDP by the proximal method of multipliers (ProxDDP: Jallet, Bambade, Mansard,
// Carpentier, IROS 2022 and T-RO 2025), on the knots' constraint terms (CostSum::addConstraint,
// activation_augmented_lagrangian.hpp).
//
// Control bounds of the models (setControlBounds) stay Box-FDDP's: the projected-Newton box QP
// for the gains and the clamped rollout. (As an augmented-Lagrangian penalty the torque box made
// bison's 1-iteration MPC plans diverge at the start of a trot; the projection never did.)
//
// Inner loop: FDDP iterations (gaps allowed, closed by a full step; line search on the merit) on
// the augmented Lagrangian  Σ cost + Σ_k w_k·a_k(r_k; ν_e, μ·μ_c), whose constraint terms the
// knots evaluate with their multiplier estimates ν_e. The solver's μ is a scale: each
// constraint's penalty parameter is μ times its own μ_c (addConstraint's mu_default, the
// inverse of its penalty weight), so constraints of different units keep the balance their
// weights give them, and at μ = 1 with ν_e = 0 the merit is the penalized problem FDDP solves. The
// stage KKT system of the paper, [H Jᵀ; J −μI]·[δz; δν] = −[g; r̃], is solved with its dual block
// eliminated at ν = ν̂(z): the primal block becomes H + Jᵀ·P·J/μ with the gradient g + Jᵀ·ν̂ (P: the
// rows whose shifted value lies outside the set), which is what the constraint terms add to each
// knot's cost derivatives, so the Riccati recursion, the gains and the gaps are FDDP's own.
//
// Outer loop (bound-constrained Lagrangian, Conn-Gould-Toint; Nocedal-Wright alg. 17.4): after a
// backward pass whose ‖Qu‖∞ meets the inner tolerance ω, the primal infeasibility (max row
// distance to its set) is compared with η: within it, ν_e ← ν̂ and η, ω tighten (η·m^β_p, ω·m^β_d
// with m = μ·bcl_reference); otherwise μ decreases by mu_update_factor (down to mu_min) and η, ω
// restart from m^α_p, m^α_d.
// It converges when the violation ≤ primal_tolerance, ‖Qu‖∞ ≤ dual_tolerance and no gap is open.
//
// MPC: solve with 1–3 iterations from the shifted primal guess and the shifted multipliers
// (shiftMultipliers), μ carried over; with update_multipliers_at_exit the multipliers take their
// first-order update at the end of every solve on whatever the budget reached, at a fixed μ (the
// real-time form: one proximal-point step of the dual per solve).
// Feedback gains: K is the Riccati gain of the augmented problem. On an active row it carries the
// stiffness 1/μ of the row, so as μ → 0 it tends to the gain of the LQR constrained to keep the
// linearized active constraints (δr = J·δz ≈ 0): the feedback does not push a constrained foot
// force out of its cone to first order. Inactive rows do not enter K.
//
// No heap allocation in solve after construction.
#include <cstdint>
#include <vector>

#include "quadmpc/solver/solver_box_fddp.hpp"

namespace quadmpc::solver {

struct ProxIterate {
  int iteration = 0;
  double cost = 0.0;                  // without the constraint terms
  double merit = 0.0;                 // the augmented Lagrangian the line search decreases
  double primal_infeasibility = 0.0;  // max over knots and rows of |r − Π_C(r)|
  double dual_infeasibility = 0.0;    // max over knots of ‖Qu‖∞ (the Lagrangian's gradient)
  double gap_norm = 0.0;
  double mu = 0.0;
  double step_length = 0.0;  // of the step taken after this backward pass (0 when none)
  bool multipliers_updated = false;
};

class SolverProxDDP : public SolverBoxFDDP {
 public:
  explicit SolverProxDDP(std::shared_ptr<ShootingProblem> problem);

  // Outer-loop parameters.
  double mu_init = 1.0;           // μ after resetMultipliers (a cold start): the penalties' own
  double mu_min = 1e-8;           // floor: smaller μ makes the augmented problem ill-conditioned
  double mu_max = 1e3;            // ceiling of setMu
  double mu_update_factor = 0.1;  // μ ← factor·μ when the violation misses η
  double primal_tolerance = 1e-6;
  double dual_tolerance = 1e-6;
  // The BCL schedule on m = μ·bcl_reference (the penalty parameter it takes a constraint of
  // μ_c = 1 to have at μ = 1): η = m^α_p after a μ change, η·m^β_p on success; ω likewise.
  double bcl_reference = 1e-2;
  double prim_alpha = 0.1, prim_beta = 0.9;
  double dual_alpha = 1.0, dual_beta = 1.0;
  // MPC: ν_e ← ν̂ at the end of each solve, μ fixed, instead of the BCL step inside it (whose
  // re-evaluation would double an iteration's cost); multipliers capped at multiplier_limit.
  bool update_multipliers_at_exit = false;
  double multiplier_limit = 1e3;  // KKT units (N for a force row, N·m per rad for a limit…)
  // β of the MPC update ν_e ← (1 − β)·ν_e + β·ν̂.
  double multiplier_step = 1.0;
  std::uint64_t multiplierUpdates() const { return multiplier_updates_; }

  // Cold start of the dual variables: every ν_e = 0, μ = mu_init, tolerances from μ.
  void resetMultipliers();
  double mu() const { return mu_; }
  void setMu(double mu);  // clamped to [mu_min, mu_max]; the tolerances restart from it
  // MPC warm start: the knots' multiplier estimates move `knots` knots towards the start (the
  // last running knot's repeat into the freed tail; the terminal knot keeps its own). Knots whose
  // constraint sizes differ from their source's start from zero. Allocation-free.
  void shiftMultipliers(int knots);

  // At the current point (after a solve: the returned trajectory's last evaluation).
  double primalInfeasibility() const { return primal_infeasibility_; }
  double dualInfeasibility() const { return dual_infeasibility_; }
  double trueCost() const { return true_cost_; }  // cost() minus the constraint terms
  // Knot k's (k = T: terminal) multipliers in KKT units (w_k·ν̂, the Lagrangian's
  // Σ yᵀ·r convention: y ≥ 0 on the negative orthant), stacked in constraint order into out
  // (resized: allocates when the size changes).
  void multipliers(int k, Eigen::VectorXd& out) const;
  // Iterations of the last solve (up to log_capacity entries).
  const std::vector<ProxIterate>& log() const { return log_; }
  static constexpr std::size_t log_capacity = 512;

 protected:
  void beginSolve() override;
  OuterStep afterBackwardPass() override;
  void endSolve() override;
  void evaluateDerivatives(bool first) override;
  bool lineSearch() override;

 private:
  const ActionDataAbstract& knotData(int k) const;
  double knotWeight(int k) const;
  void pushPenalty();  // μ·w_k into every knot's constraint data
  void restartTolerances();
  // The outer decision on the current point: ν_e ← ν̂ when the violation is within η, else a
  // smaller μ. Changes the objective.
  void outerStep();
  // Violation and cost without the constraint terms from the knots' last evaluation.
  void computeConstraintStats();

  double mu_ = 1e-2;
  double eta_ = 1.0;    // primal tolerance of the current outer iteration
  double omega_ = 1.0;  // inner (dual) tolerance
  double primal_infeasibility_ = 0.0;
  double dual_infeasibility_ = 0.0;
  double true_cost_ = 0.0;
  bool data_at_current_point_ = false;    // the knots' values are those of xs_, us_
  std::uint64_t multiplier_updates_ = 0;  // MPC updates taken (endSolve)
  std::vector<double> weight_used_;       // w_k the estimates were last expressed with, T+1
  std::vector<ProxIterate> log_;
};

}  // namespace quadmpc::solver
