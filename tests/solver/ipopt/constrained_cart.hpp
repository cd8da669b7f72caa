#pragma once
// A small nonlinear constrained problem for the cross-check: the solver tests' cart with
// quadratic drag and a weak pendulum term (a = u − drag·v² − gravity·sin p), driven from rest to
// p = 1 in 3 s under a control box |u| ≤ u_max, a speed limit v ≤ v_max (an inequality row) and
// a terminal equality p_T = 1. The limits are chosen so that both bind on the optimum.
#include <memory>

#include "quadmpc/solver/residual_linear.hpp"
#include "solver_test_models.hpp"

namespace quadmpc::solver::test {

struct ConstrainedCartOptions {
  int T = 30;
  double dt = 0.1;
  double drag = 0.5, gravity = 0.3;
  double u_max = 0.5, v_max = 0.5;
  double mu_default = 1e-2;
};

inline std::shared_ptr<ShootingProblem> constrainedCartProblem(
    const ConstrainedCartOptions& o = {}) {
  auto dynamics = std::make_shared<CartDynamics>(o.drag, o.gravity);
  auto state = dynamics->statePtr();
  auto running_costs = std::make_shared<CostSum>(state, 1);
  running_costs->addTerm("u",
                         std::make_shared<CostModelResidual>(
                             std::make_shared<ResidualControl>(state, Eigen::VectorXd::Zero(1))),
                         0.01 / o.dt);
  running_costs->addConstraint("u_box",
                               std::make_shared<ResidualControl>(state, Eigen::VectorXd::Zero(1)),
                               ConstraintSet::box(Eigen::VectorXd::Constant(1, -o.u_max),
                                                  Eigen::VectorXd::Constant(1, o.u_max)),
                               o.mu_default);
  // v − v_max ≤ 0.
  running_costs->addConstraint("v_max",
                               std::make_shared<ResidualLinear>(
                                   state, Eigen::RowVector2d(0.0, 1.0), Eigen::MatrixXd::Zero(1, 1),
                                   Eigen::VectorXd::Constant(1, -o.v_max)),
                               ConstraintSet::negativeOrthant(1), o.mu_default);
  auto terminal_costs = std::make_shared<CostSum>(state, 1);
  terminal_costs->addTerm("goal",
                          std::make_shared<CostModelResidual>(
                              std::make_shared<ResidualState>(state, Eigen::Vector2d(1.0, 0.0), 1),
                              std::make_shared<ActivationWeightedQuad>(Eigen::Vector2d(1.0, 10.0))),
                          1.0);
  // p_T − 1 = 0.
  terminal_costs->addConstraint(
      "arrive",
      std::make_shared<ResidualLinear>(state, Eigen::RowVector2d(1.0, 0.0),
                                       Eigen::MatrixXd::Zero(1, 1),
                                       Eigen::VectorXd::Constant(1, -1.0)),
      ConstraintSet::equality(1), o.mu_default);
  auto running = std::make_shared<IntegratedActionModelEuler>(
      std::make_shared<DifferentialActionModelCosted>(dynamics, running_costs), o.dt);
  auto terminal = std::make_shared<IntegratedActionModelEuler>(
      std::make_shared<DifferentialActionModelCosted>(dynamics, terminal_costs), 0.0);
  std::vector<ShootingProblem::ModelPtr> knots(static_cast<std::size_t>(o.T), running);
  return std::make_shared<ShootingProblem>(Eigen::Vector2d::Zero(), knots, terminal);
}

}  // namespace quadmpc::solver::test
