// The touchdown (impulse) knot: the feet stop, and its analytic derivatives (next state and
// impulses) match finite differences on the manifold.
#include <gtest/gtest.h>

#include "multibody_test_support.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/multibody/impulse.hpp"
#include "quadmpc/solver/multibody/residual_contact.hpp"

namespace quadmpc::solver::test {
namespace {

std::shared_ptr<ActionModelImpulse> impulseKnot(const std::shared_ptr<StateMultibody>& state,
                                                int feet) {
  dynamics::ContactSet set;
  set.frame = dynamics::ReferenceFrame::LocalWorldAligned;
  for (int f = 0; f < feet; ++f) set.add(state->model().frameId(kQ12Feet[3 - f]));
  auto costs = std::make_shared<CostSum>(state, 0);
  costs->addTerm(
      "impulse",
      std::make_shared<CostModelResidual>(std::make_shared<ResidualContactForce>(
          state, state->model().frameId(kQ12Feet[3]), Eigen::Vector3d(0.1, 0.2, 0.3), 0)),
      1.0);
  return std::make_shared<ActionModelImpulse>(state, costs, set);
}

void expectImpulseDerivatives(int feet, unsigned seed) {
  auto state = std::make_shared<StateMultibody>(q12Model());
  auto knot = impulseKnot(state, feet);
  auto data = knot->createData();
  std::mt19937 rng(seed);
  const Eigen::VectorXd x = randomState(state->model(), rng, 2.0);
  const Eigen::VectorXd none(0);
  knot->calc(*data, x, none);
  const Eigen::VectorXd xnext = data->xnext;
  auto next = [&](const Eigen::VectorXd& xx) {
    knot->calc(*data, xx, none);
    Eigen::VectorXd d(36);
    state->diff(xnext, data->xnext, d);
    return d;
  };
  auto impulses = [&](const Eigen::VectorXd& xx) {
    knot->calc(*data, xx, none);
    return Eigen::VectorXd(static_cast<ActionDataImpulse&>(*data).multibody.lambda);
  };
  const Eigen::MatrixXd Fx_fd = manifoldJacobian(*state, next, x);
  const Eigen::MatrixXd dL_fd = manifoldJacobian(*state, impulses, x);
  knot->calcDiff(*data, x, none);
  auto& d = static_cast<ActionDataImpulse&>(*data);
  EXPECT_LT(relativeError(d.Fx, Fx_fd), 1e-5) << "feet " << feet;
  EXPECT_LT(relativeError(d.multibody.pin->dlambda_dx.topRows(3 * feet), dL_fd), 1e-5)
      << "feet " << feet;
  // The impulse-force cost's gradient goes through ∂Λ/∂x.
  const Eigen::VectorXd r = d.costs->terms[0]->residual->r;
  EXPECT_LT((d.Lx - dL_fd.topRows(3).transpose() * r).lpNorm<Eigen::Infinity>(),
            1e-5 * std::max(1.0, d.Lx.lpNorm<Eigen::Infinity>()));
}

TEST(SolverMultibodyImpulse, OneFootDerivatives) {
  expectImpulseDerivatives(1, 31);
}
TEST(SolverMultibodyImpulse, FourFeetDerivatives) {
  expectImpulseDerivatives(4, 32);
}

TEST(SolverMultibodyImpulse, FeetStopAndConfigurationHolds) {
  auto state = std::make_shared<StateMultibody>(q12Model());
  auto knot = impulseKnot(state, 2);
  auto data = knot->createData();
  std::mt19937 rng(33);
  const Eigen::VectorXd x = randomState(state->model(), rng, 2.0);
  knot->calc(*data, x, Eigen::VectorXd(0));
  EXPECT_EQ((data->xnext.head(19) - x.head(19)).lpNorm<Eigen::Infinity>(), 0.0);
  dynamics::Data pin(state->model());
  dynamics::computeJointJacobians(state->model(), pin, x.head(19));
  for (int f = 0; f < 2; ++f) {
    Eigen::Matrix3Xd J(3, 18);
    dynamics::getFrameTranslationJacobian(state->model(), pin,
                                          state->model().frameId(kQ12Feet[3 - f]),
                                          dynamics::ReferenceFrame::LocalWorldAligned, J);
    EXPECT_LT((J * data->xnext.tail(18)).norm(), 1e-9);
    EXPECT_GT((J * x.tail(18)).norm(), 1e-3);
  }
  EXPECT_THROW(
      ActionModelImpulse(state, std::make_shared<CostSum>(state, 12), dynamics::ContactSet{}),
      std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::solver::test
