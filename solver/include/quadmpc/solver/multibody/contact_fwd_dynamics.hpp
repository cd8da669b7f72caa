#pragma once
// Contact forward dynamics of a floating-base robot as a differential action model:
//   [M Jcᵀ; Jc 0]·[a; -λ] = [τ - h; -γ],  τ = [0₆; u]  (actuation on the joints only),
// with the knot's set of active 3D point contacts (none: free dynamics), plus a CostSum whose
// residuals read the kinematics and contact forces through MultibodySharedData.
// calcDiff runs the fused contact-dynamics derivatives, which recompute the values too, so the
// residual derivatives see a consistent workspace.
#include <memory>

#include "quadmpc/dynamics/contact_dynamics.hpp"
#include "quadmpc/solver/cost_sum.hpp"
#include "quadmpc/solver/differential_action.hpp"
#include "quadmpc/solver/multibody/shared_data.hpp"
#include "quadmpc/solver/multibody/state_multibody.hpp"

namespace quadmpc::solver {

class DifferentialActionModelContactFwdDynamics;

struct DifferentialActionDataContactFwdDynamics : DifferentialActionDataAbstract {
  explicit DifferentialActionDataContactFwdDynamics(
      const DifferentialActionModelContactFwdDynamics& model);
  MultibodySharedData multibody;
  Eigen::VectorXd tau;  // nv: [0; u]
  std::unique_ptr<CostSumData> costs;
};

class DifferentialActionModelContactFwdDynamics final : public DifferentialActionModelAbstract {
 public:
  // The robot must have a floating base (nu = nv - 6 joint torques).
  DifferentialActionModelContactFwdDynamics(std::shared_ptr<const StateMultibody> state,
                                            std::shared_ptr<CostSum> costs,
                                            const dynamics::ContactSet& contacts = {});

  void calc(DifferentialActionDataAbstract& data, ConstVectorRef x,
            ConstVectorRef u) const override;
  void calc(DifferentialActionDataAbstract& data, ConstVectorRef x) const override;
  void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                ConstVectorRef u) const override;
  void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x) const override;
  void calcAndDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                   ConstVectorRef u) const override;
  std::shared_ptr<DifferentialActionDataAbstract> createData() const override;
  // The robot's dynamics::Data (MultibodySharedData::pin) is per-thread work space.
  void reserveScratch(Scratch& scratch) const override;

  // The contact set and the costs are knot parameters: change them in place between solves
  // (no allocation). Not while a solve is running.
  dynamics::ContactSet& contacts() const { return contacts_; }
  CostSum& costs() const { return *costs_; }
  const dynamics::Model& robot() const { return *model_; }

  // Joint torques that hold x with zero acceleration with the current contacts (least-norm
  // split between torques and contact forces). Allocates: set-up and initial guesses only.
  Eigen::VectorXd quasiStatic(const Eigen::VectorXd& x) const;

 private:
  // The dynamics with their derivatives, then the costs' (with their values too when asked).
  void dynamicsAndCostDerivatives(DifferentialActionDataAbstract& data, ConstVectorRef x,
                                  ConstVectorRef u, bool with_cost_values) const;
  void costDerivatives(DifferentialActionDataContactFwdDynamics& d, ConstVectorRef x,
                       ConstVectorRef u, bool with_values) const;
  // Points the shared data at the workspace of the data's current scratch.
  dynamics::Data& workspace(DifferentialActionDataContactFwdDynamics& d) const;

  std::shared_ptr<const dynamics::Model> model_;
  std::shared_ptr<CostSum> costs_;
  mutable dynamics::ContactSet contacts_;
};

}  // namespace quadmpc::solver
