#pragma once
// Classical Runge-Kutta 4 discretization of a differential action model on x = [q; v], with the
// tangent dynamics ẋ = [v; a(x, u)] and a zero-order hold on u:
//   kᵢ = ẋ(xᵢ),  x₁ = x,  x₂ = x ⊕ ½dt·k₁,  x₃ = x ⊕ ½dt·k₂,  x₄ = x ⊕ dt·k₃,
//   x⁺ = x ⊕ dt/6·(k₁ + 2k₂ + 2k₃ + k₄),  cost = dt/6·(l₁ + 2l₂ + 2l₃ + l₄).
// Derivatives follow the stages by the chain rule (Gauss-Newton cost Hessian). Four differential
// evaluations per knot, so it costs about four Euler knots; it is an option for accuracy.
#include <array>
#include <memory>

#include "quadmpc/solver/action.hpp"
#include "quadmpc/solver/differential_action.hpp"

namespace quadmpc::solver {

class IntegratedActionModelRK4;

struct IntegratedActionDataRK4 : ActionDataAbstract {
  explicit IntegratedActionDataRK4(const IntegratedActionModelRK4& model);

  std::array<std::shared_ptr<DifferentialActionDataAbstract>, 4> differential;
  std::array<Eigen::VectorXd, 4> xs;            // stage states (nx)
  std::array<Eigen::VectorXd, 4> ks;            // stage tangent rates (ndx)
  std::array<Eigen::MatrixXd, 4> dx_dx, dx_du;  // ∂xᵢ/∂x (ndx × ndx), ∂xᵢ/∂u (ndx × nu)
  std::array<Eigen::MatrixXd, 4> dk_dx, dk_du;  // ∂kᵢ/∂x, ∂kᵢ/∂u
  Eigen::VectorXd step;                         // ndx: the stage increment or the final combination
  Eigen::MatrixXd Jx, Jdx;                      // ndx × ndx
  Eigen::MatrixXd tmp_xx, tmp_xu;               // ndx × ndx, ndx × nu
};

class IntegratedActionModelRK4 final : public ActionModelAbstract {
 public:
  IntegratedActionModelRK4(std::shared_ptr<const DifferentialActionModelAbstract> differential,
                           double dt);

  void calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calc(ActionDataAbstract& data, ConstVectorRef x) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x) const override;
  std::shared_ptr<ActionDataAbstract> createData() const override;
  void reserveScratch(Scratch& scratch) const override;

  double dt() const { return dt_; }
  const DifferentialActionModelAbstract& differential() const { return *differential_; }

 private:
  // Hands the knot's scratch to the stages' data (a problem may lend another on every call).
  static void lendToStages(IntegratedActionDataRK4& d);

  std::shared_ptr<const DifferentialActionModelAbstract> differential_;
  double dt_;
};

}  // namespace quadmpc::solver
