// The augmented-Lagrangian activation against central differences and its closed forms, and the
// constraint sets' checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "quadmpc/solver/activation_augmented_lagrangian.hpp"
#include "quadmpc/solver/cost_sum.hpp"
#include "quadmpc/solver/residual.hpp"
#include "quadmpc/solver/state_vector.hpp"

namespace quadmpc::solver {
namespace {

std::vector<ConstraintSet> sets() {
  Eigen::VectorXd lo(5), hi(5);
  lo << -1.0, -0.5, -std::numeric_limits<double>::infinity(), 0.0, -2.0;
  hi << 1.0, 0.5, 0.3, std::numeric_limits<double>::infinity(), -1.0;
  return {ConstraintSet::equality(5), ConstraintSet::negativeOrthant(5),
          ConstraintSet::box(lo, hi)};
}

TEST(ConstraintActivation, GradientIsTheMultiplierAndMatchesDifferences) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const ConstraintSet& set : sets()) {
    ActivationAugmentedLagrangian activation(set, 0.1);
    auto data = activation.createData();
    auto& c = static_cast<ConstraintData&>(*data);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd r(5);
      for (int i = 0; i < 5; ++i) {
        r[i] = u(rng);
        c.estimate[i] = set.kind() == ConstraintSet::Kind::kEquality ? u(rng) : std::abs(u(rng));
      }
      activation.calcDiff(*data, r);
      const Eigen::VectorXd gradient = data->Ar, hessian = data->Arr;
      const double h = 1e-6;
      for (int i = 0; i < 5; ++i) {
        Eigen::VectorXd rp = r, rm = r;
        rp[i] += h;
        rm[i] -= h;
        activation.calc(*data, rp);
        const double ap = data->a;
        const Eigen::VectorXd gp = data->Ar;
        activation.calc(*data, rm);
        const double am = data->a;
        const Eigen::VectorXd gm = data->Ar;
        EXPECT_NEAR(gradient[i], (ap - am) / (2 * h), 1e-6);
        // Away from the set's boundary (kinks) the Hessian diagonal is the gradient's slope.
        const double s = r[i] + c.mu * c.estimate[i];
        if (std::abs(s - set.project(i, s)) > 1e-3 || std::abs(s - set.project(i, s)) == 0.0) {
          EXPECT_NEAR(hessian[i], (gp[i] - gm[i]) / (2 * h), 1e-4);
        }
      }
      // ν̂ = ν_e + r/μ on the equality; ν̂ ≥ 0 on the orthant.
      activation.calc(*data, r);
      if (set.kind() == ConstraintSet::Kind::kEquality) {
        EXPECT_LT((data->Ar - (c.estimate + r / c.mu)).norm(), 1e-12);
      }
      if (set.kind() == ConstraintSet::Kind::kNegativeOrthant) {
        EXPECT_GE(data->Ar.minCoeff(), 0.0);
      }
    }
  }
}

TEST(ConstraintActivation, ViolationIsTheDistanceToTheSet) {
  ActivationAugmentedLagrangian orthant(ConstraintSet::negativeOrthant(3), 1.0);
  auto data = orthant.createData();
  orthant.calc(*data, Eigen::Vector3d(-1.0, 0.25, 0.5));
  EXPECT_DOUBLE_EQ(static_cast<ConstraintData&>(*data).violation, 0.5);
  orthant.calc(*data, Eigen::Vector3d(-1.0, std::nan(""), 0.5));
  EXPECT_TRUE(std::isinf(static_cast<ConstraintData&>(*data).violation));
  // Evaluated but out of the cost: the violation is still reported.
  static_cast<ConstraintData&>(*data).in_cost = false;
  orthant.calcDiff(*data, Eigen::Vector3d(-1.0, 0.25, 0.5));
  orthant.calc(*data, Eigen::Vector3d(-1.0, 0.25, 0.5));
  EXPECT_EQ(data->a, 0.0);
  EXPECT_EQ(data->Ar.norm(), 0.0);
  EXPECT_EQ(data->Arr.norm(), 0.0);
  EXPECT_DOUBLE_EQ(static_cast<ConstraintData&>(*data).violation, 0.5);
}

TEST(ConstraintActivation, ZeroMultipliersGiveTheQuadraticPenalty) {
  ActivationAugmentedLagrangian box(
      ConstraintSet::box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)), 0.01);
  auto data = box.createData();
  box.calc(*data, Eigen::Vector2d(1.5, -0.5));
  EXPECT_NEAR(data->a, 0.5 / 0.01 * 0.25, 1e-12);
}

// In a cost sum: an inactive constraint term says so and reads as satisfied; switched back on it
// is evaluated again.
TEST(ConstraintActivation, AnInactiveTermReadsAsSatisfiedAndSaysSo) {
  auto state = std::make_shared<StateVector>(2);
  CostSum costs(state, 1);
  const int index = costs.addConstraint(
      "u_box", std::make_shared<ResidualControl>(state, Eigen::VectorXd::Zero(1)),
      ConstraintSet::box(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)),
      0.1);
  DataCollectorAbstract shared;
  auto data = costs.createData(&shared);
  ASSERT_EQ(data->constraints.size(), 1u);
  const ConstraintData& c = *data->constraints[0];
  const Eigen::Vector2d x(0.0, 0.0);
  costs.calc(*data, x, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_TRUE(c.active);
  EXPECT_DOUBLE_EQ(c.violation, 2.0);
  EXPECT_GT(data->cost, 0.0);
  costs.term(index).active = false;
  costs.calc(*data, x, Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_FALSE(c.active);
  EXPECT_EQ(c.violation, 0.0);
  EXPECT_EQ(data->cost, 0.0);
  costs.term(index).active = true;
  costs.calc(*data, x, Eigen::VectorXd::Constant(1, -3.0));
  EXPECT_TRUE(c.active);
  EXPECT_DOUBLE_EQ(c.violation, 2.0);
  EXPECT_THROW(costs.constraintActivation(costs.addTerm(
                   "plain",
                   std::make_shared<CostModelResidual>(
                       std::make_shared<ResidualControl>(state, Eigen::VectorXd::Zero(1))),
                   1.0)),
               std::invalid_argument);
}

TEST(ConstraintSet, RejectsBadBoxesAndMu) {
  EXPECT_THROW(ConstraintSet::box(Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)),
               std::invalid_argument);
  EXPECT_THROW(ConstraintSet::box(Eigen::Vector2d(std::nan(""), 0), Eigen::Vector2d(0, 1)),
               std::invalid_argument);
  EXPECT_THROW(ConstraintSet::equality(0), std::invalid_argument);
  EXPECT_THROW(ActivationAugmentedLagrangian(ConstraintSet::equality(1), 0.0),
               std::invalid_argument);
  ConstraintSet eq = ConstraintSet::equality(2);
  EXPECT_THROW(eq.setBounds(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)), std::logic_error);
}

}  // namespace
}  // namespace quadmpc::solver
