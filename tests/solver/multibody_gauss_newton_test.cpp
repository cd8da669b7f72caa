// The 3-row configuration residuals (frame translation, CoM) form their Gauss-Newton derivatives
// on the dofs their Jacobian can reach only (a foot: the base and its leg), and the frame
// translation writes only those Jacobian columns. Against the dense formulas
// Lx = Rxᵀ·(w∘r), Lxx = Rxᵀ·diag(w)·Rx and finite-difference Jacobians, with distinct weights and
// on data evaluated before at another state (a stale entry would show).
#include <gtest/gtest.h>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/multibody/residual_kinematics.hpp"

namespace quadmpc::solver::test {
namespace {

using Knot = DifferentialActionModelContactFwdDynamics;
using KnotData = DifferentialActionDataContactFwdDynamics;

void expectGaussNewton(const std::shared_ptr<ResidualModelAbstract>& residual, const char* name,
                       unsigned seed) {
  auto model = q12Model();
  auto state = std::make_shared<StateMultibody>(model);
  auto costs = std::make_shared<CostSum>(state, 12);
  const Eigen::Vector3d weights(2.0, 0.5, 3.0);
  costs->addTerm(name,
                 std::make_shared<CostModelResidual>(
                     residual, std::make_shared<ActivationWeightedQuad>(weights)),
                 1.0);
  auto knot = std::make_shared<Knot>(state, costs, dynamics::ContactSet{});
  auto data = knot->createData();
  auto& d = static_cast<KnotData&>(*data);
  const CostData& c = *d.costs->terms[0];
  std::mt19937 rng(seed);
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(12);
  for (int round = 0; round < 2; ++round) {
    const Eigen::VectorXd x = randomState(*model, rng);
    auto r_of_x = [&](const Eigen::VectorXd& xx) {
      knot->calc(*data, xx, u);
      return Eigen::VectorXd(c.residual->r);
    };
    const Eigen::MatrixXd Rx_fd = manifoldJacobian(*state, r_of_x, x);
    knot->calc(*data, x, u);
    knot->calcDiff(*data, x, u);
    const ResidualData& R = *c.residual;
    EXPECT_LT(relativeError(R.Rx, Rx_fd), 1e-5) << name << " round " << round;
    const Eigen::VectorXd Lx = R.Rx.transpose() * weights.cwiseProduct(R.r);
    const Eigen::MatrixXd Lxx = R.Rx.transpose() * weights.asDiagonal() * R.Rx;
    const double scale = std::max(1.0, Lxx.lpNorm<Eigen::Infinity>());
    EXPECT_LT((c.Lx - Lx).lpNorm<Eigen::Infinity>(), 1e-12 * scale) << name << " round " << round;
    EXPECT_LT((c.Lxx - Lxx).lpNorm<Eigen::Infinity>(), 1e-12 * scale) << name << " round " << round;
    EXPECT_GT(Lx.lpNorm<Eigen::Infinity>(), 1e-6) << name;
    EXPECT_TRUE(c.Lu.isZero(0.0) && c.Luu.isZero(0.0) && c.Lxu.isZero(0.0)) << name;
    // The sum of the one term equals it.
    EXPECT_TRUE(d.costs->Lxx == c.Lxx) << name;
    EXPECT_TRUE(d.costs->Lx == c.Lx) << name;
  }
}

TEST(SolverGaussNewtonOnDofs, FrameTranslationOfEveryFoot) {
  auto state = std::make_shared<StateMultibody>(q12Model());
  for (int f = 0; f < 4; ++f) {
    const int frame = q12Model()->frameId(kQ12Feet[f]);
    expectGaussNewton(std::make_shared<ResidualFrameTranslation>(
                          state, frame, Eigen::Vector3d(0.2, -0.1, 0.05), 12),
                      kQ12Feet[f], 40 + f);
  }
}

// A frame on the base: its path is the base's six dofs only.
TEST(SolverGaussNewtonOnDofs, FrameTranslationOfTheBase) {
  auto model = q12Model();
  auto state = std::make_shared<StateMultibody>(model);
  int frame = -1;
  for (int f = 0; f < static_cast<int>(model->frames.size()) && frame < 0; ++f) {
    if (model->frames[static_cast<std::size_t>(f)].body == 0) frame = f;
  }
  ASSERT_GE(frame, 0);
  ASSERT_EQ(model->lastDofOnPath(0), 5);
  expectGaussNewton(
      std::make_shared<ResidualFrameTranslation>(state, frame, Eigen::Vector3d(0.1, 0.2, 0.3), 12),
      "base frame", 50);
}

TEST(SolverGaussNewtonOnDofs, CenterOfMass) {
  auto state = std::make_shared<StateMultibody>(q12Model());
  expectGaussNewton(
      std::make_shared<ResidualCoMPosition>(state, Eigen::Vector3d(0.0, 0.0, 0.3), 12), "com", 60);
}

}  // namespace
}  // namespace quadmpc::solver::test
