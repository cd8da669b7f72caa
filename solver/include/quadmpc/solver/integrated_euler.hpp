#pragma once
// Symplectic Euler discretization of a differential action model on x = [q; v]:
//   v⁺ = v + a·dt,  q⁺ = q ⊕ v⁺·dt,  cost = l(x, u)·dt.
// Written as one state step x⁺ = x ⊕ δ with δ = [v⁺·dt; a·dt], so any manifold that implements
// integrate/Jintegrate works and Fx = Jx + Jδ·∂δ/∂x, Fu = Jδ·∂δ/∂u.
#include <memory>

#include "quadmpc/solver/action.hpp"
#include "quadmpc/solver/differential_action.hpp"

namespace quadmpc::solver {

class IntegratedActionModelEuler;

struct IntegratedActionDataEuler : ActionDataAbstract {
  explicit IntegratedActionDataEuler(const IntegratedActionModelEuler& model);

  std::shared_ptr<DifferentialActionDataAbstract> differential;
  Eigen::VectorXd dx;  // ndx: the step δ
  // The leading nb × nb blocks of the integrate Jacobians Jx, Jδ (nb = the state's
  // jacobianDenseBlock, when nb ≤ nv), which the factors point to; empty for other states. The
  // full ndx × ndx Jacobians and the products' temporaries are per-thread work space (Scratch).
  Eigen::MatrixXd Jx;
  Eigen::MatrixXd Jdx;
};

class IntegratedActionModelEuler final : public ActionModelAbstract {
 public:
  // dt = 0 makes a terminal knot (cost not scaled, state held).
  IntegratedActionModelEuler(std::shared_ptr<const DifferentialActionModelAbstract> differential,
                             double dt);

  void calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calc(ActionDataAbstract& data, ConstVectorRef x) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x) const override;
  using ActionModelAbstract::calcAndDiff;
  void calcAndDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  std::shared_ptr<ActionDataAbstract> createData() const override;
  void reserveScratch(Scratch& scratch) const override;

  double dt() const { return dt_; }
  // The cost is the rate's integral l·dt, constraint terms included.
  double constraintWeight() const override { return dt_; }
  void setDt(double dt);
  const DifferentialActionModelAbstract& differential() const { return *differential_; }

 private:
  // Next state and cost from the differential data; then Fx, Fu, L* (needs step first).
  void step(IntegratedActionDataEuler& d, ConstVectorRef x) const;
  // Hands the knot's scratch to the differential data (a problem may lend a different one on
  // every call).
  static void lendToDifferential(IntegratedActionDataEuler& d);
  void stepDerivatives(IntegratedActionDataEuler& d, ConstVectorRef x) const;
  // For states whose integrate Jacobians are identity outside an nb × nb block (nb ≤ nv): Fx, Fu
  // with block products only, and the factors the backward pass exploits.
  void structuredStepDerivatives(IntegratedActionDataEuler& d, ConstVectorRef x, int nb) const;

  std::shared_ptr<const DifferentialActionModelAbstract> differential_;
  double dt_;
};

}  // namespace quadmpc::solver
