#pragma once
// A constraint r(x, u) ∈ C as an activation: the augmented-Lagrangian term of the proximal method
// of multipliers (the primal form of ProxDDP's merit function, Jallet et al. 2022),
//   a(r) = 1/(2μ)·‖s − Π_C(s)‖² − μ/2·‖ν_e‖²,   s = r + μ·ν_e,
// with the multiplier estimate ν_e and the penalty parameter μ kept per knot in the data.
//   ∂a/∂r = ν̂ = (s − Π_C(s))/μ, the first-order multiplier (ν̂ ≥ 0 on the orthant),
//   ∂²a/∂r² = diag(1/μ where s lies outside C, else 0) (generalized Hessian of the projection).
// The minimizer over the primal variables of Σ cost + Σ a is the proximal subproblem the ProxDDP
// outer loop updates ν_e ← ν̂ after. With ν_e = 0 and a fixed μ it is the quadratic penalty
// 1/(2μ)·dist_C(r)², so a solver that knows nothing of constraints (FDDP) sees the penalty a
// weight of 1/μ gives, as the penalty costs did before.
#include "quadmpc/solver/activation.hpp"
#include "quadmpc/solver/constraint_set.hpp"

namespace quadmpc::solver {

struct ResidualData;

struct ConstraintData : ActivationData {
  ConstraintData(int nr, double mu_default, const ConstraintSet& set);
  Eigen::VectorXd estimate;  // ν_e (nr): the outer loop's multiplier estimate
  double mu;                 // penalty parameter (> 0)
  double mu_default;       // the model's: the constraint's own scale, which ProxDDP's μ multiplies
  double violation = 0.0;  // max over rows of |r − Π_C(r)| at the last calc
  // false: the constraint is evaluated (residual, Jacobians, violation) but adds nothing to the
  // cost (a = 0, ν̂ = 0), for a solver that handles it outside the knot (the Ipopt cross-check).
  bool in_cost = true;
  // Whether the cost sum evaluated the term at its last calc (CostSum::setActive): an inactive
  // one reads as satisfied, and its residual data is stale.
  bool active = true;
  const ConstraintSet* set;  // the model's
  // The residual's data (r, Rx, Ru at the last calc/calcDiff), bound by the cost sum.
  const ResidualData* residual = nullptr;
  // Ar is the multiplier ν̂ after calc.
  const Eigen::VectorXd& multiplier() const { return Ar; }
};

class ActivationAugmentedLagrangian final : public ActivationModelAbstract {
 public:
  // mu_default: the μ new data start with (the penalty a solver without multipliers sees).
  ActivationAugmentedLagrangian(ConstraintSet set, double mu_default);
  // Value, ν̂ (Ar) and the violation: the outer loop reads ν̂ after a calc alone.
  void calc(ActivationData& data, ConstVectorRef r) const override;
  // Also the Hessian diagonal (Arr).
  void calcDiff(ActivationData& data, ConstVectorRef r) const override;
  std::unique_ptr<ActivationData> createData() const override;

  const ConstraintSet& set() const { return set_; }
  ConstraintSet& set() { return set_; }  // box bounds change in place
  double defaultMu() const { return mu_default_; }

 private:
  ConstraintSet set_;
  double mu_default_;
};

}  // namespace quadmpc::solver
