#pragma once
// A touchdown knot: the feet of the impulse set hit the ground plastically, so the velocity
// jumps to v⁺ with J·v⁺ = 0 while q stays:
//   M·(v⁺ − v) − Jᵀ·Λ = 0,  J·v⁺ = 0   (Λ: the impulses, 3 per foot, world axes).
// x⁺ = [q; v⁺], no control (nu = 0), cost = the cost sum at x (not scaled by a time step).
// Residuals see Λ as the contact "forces" (pin->lambda) and, after calcDiff, their derivatives
// (pin->dlambda_dx), so ResidualContactForce regularizes impulses too.
//
// The derivatives are dynamics::computeImpulseDynamicsDerivatives (the two equations
// differentiated at the solution, like the contact dynamics).
#include <memory>

#include "quadmpc/dynamics/contact_dynamics.hpp"
#include "quadmpc/solver/action.hpp"
#include "quadmpc/solver/cost_sum.hpp"
#include "quadmpc/solver/multibody/shared_data.hpp"
#include "quadmpc/solver/multibody/state_multibody.hpp"

namespace quadmpc::solver {

class ActionModelImpulse;

struct ActionDataImpulse : ActionDataAbstract {
  explicit ActionDataImpulse(const ActionModelImpulse& model);
  MultibodySharedData multibody;  // pin->ddq = v⁺, lambda = Λ
  std::unique_ptr<CostSumData> costs;
};

class ActionModelImpulse final : public ActionModelAbstract {
 public:
  // The impulse set must use LOCAL_WORLD_ALIGNED; its Baumgarte gains are ignored.
  ActionModelImpulse(std::shared_ptr<const StateMultibody> state, std::shared_ptr<CostSum> costs,
                     const dynamics::ContactSet& impulses);

  void calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  std::shared_ptr<ActionDataAbstract> createData() const override;
  // The robot's dynamics::Data (MultibodySharedData::pin) is per-thread work space.
  void reserveScratch(Scratch& scratch) const override;

  // Knot parameters, changeable in place between solves.
  dynamics::ContactSet& impulses() const { return impulses_; }
  CostSum& costs() const { return *costs_; }
  const dynamics::Model& robot() const { return *model_; }

 private:
  // Points the shared data at the workspace of the data's current scratch.
  dynamics::Data& workspace(ActionDataImpulse& d) const;

  std::shared_ptr<const dynamics::Model> model_;
  std::shared_ptr<CostSum> costs_;
  mutable dynamics::ContactSet impulses_;
};

}  // namespace quadmpc::solver
