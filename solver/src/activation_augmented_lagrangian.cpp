#include "quadmpc/solver/activation_augmented_lagrangian.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadmpc::solver {

ConstraintData::ConstraintData(int nr, double mu_default, const ConstraintSet& constraint_set)
    : ActivationData(nr),
      estimate(Eigen::VectorXd::Zero(nr)),
      mu(mu_default),
      mu_default(mu_default),
      set(&constraint_set) {}

ActivationAugmentedLagrangian::ActivationAugmentedLagrangian(ConstraintSet set, double mu_default)
    : ActivationModelAbstract(set.nr()), set_(std::move(set)), mu_default_(mu_default) {
  if (!(mu_default > 0.0) || !std::isfinite(mu_default)) {
    throw std::invalid_argument("ActivationAugmentedLagrangian: mu must be finite and > 0");
  }
}

void ActivationAugmentedLagrangian::calc(ActivationData& data, ConstVectorRef r) const {
  auto& d = static_cast<ConstraintData&>(data);
  const double mu = d.mu, inv_mu = 1.0 / mu;
  double sum_d2 = 0.0, violation = 0.0;
  const double in_cost = d.in_cost ? 1.0 : 0.0;
  for (int i = 0; i < set_.nr(); ++i) {
    const double s = r[i] + mu * d.estimate[i];
    const double outside = s - set_.project(i, s);
    d.Ar[i] = in_cost * outside * inv_mu;
    sum_d2 += outside * outside;
    const double v = std::abs(r[i] - set_.project(i, r[i]));
    // A NaN residual shows as an infinite violation (and stays so: NaN compares false).
    if (!(v <= violation)) violation = std::isnan(v) ? std::numeric_limits<double>::infinity() : v;
  }
  d.violation = violation;
  d.a = d.in_cost ? 0.5 * inv_mu * sum_d2 - 0.5 * mu * d.estimate.squaredNorm() : 0.0;
}

void ActivationAugmentedLagrangian::calcDiff(ActivationData& data, ConstVectorRef r) const {
  auto& d = static_cast<ConstraintData&>(data);
  if (!d.in_cost) {
    d.Ar.setZero();
    d.Arr.setZero();
    return;
  }
  const double mu = d.mu, inv_mu = 1.0 / mu;
  for (int i = 0; i < set_.nr(); ++i) {
    const double s = r[i] + mu * d.estimate[i];
    const double outside = s - set_.project(i, s);
    d.Ar[i] = outside * inv_mu;
    // The equality's projection is constant: its rows are always active.
    const bool active = set_.kind() == ConstraintSet::Kind::kEquality || outside != 0.0;
    d.Arr[i] = active ? inv_mu : 0.0;
  }
}

std::unique_ptr<ActivationData> ActivationAugmentedLagrangian::createData() const {
  return std::make_unique<ConstraintData>(nr(), mu_default_, set_);
}

}  // namespace quadmpc::solver
