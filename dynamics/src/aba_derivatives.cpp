// Forward-dynamics derivatives from the inverse-dynamics ones: differentiating
// M(q)·ddq + h(q, v) = τ at ddq = M⁻¹·(τ - h) gives ∂ddq/∂x = -M⁻¹·∂RNEA/∂x and ∂ddq/∂τ = M⁻¹.
// The world-frame sweep that yields M and h also prepares the derivative pass, so the whole
// costs one kinematic sweep, two backward sweeps and the branch-sparse solves.
#include "contact_system.hpp"
#include "non_finite_guard.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "quadmpc/dynamics/derivatives.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {

void computeABADerivatives(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                           const Eigen::Ref<const VectorX>& v,
                           const Eigen::Ref<const VectorX>& tau) {
  static const ContactSet kNoContacts{};
  detail::beginGuardedCall(data);
  detail::prepareContactSystem(model, data, q, v, kNoContacts, true, &tau);
  detail::solveContactSystem(model, data, tau, kNoContacts);
  detail::accelerationPass(model, data, v, data.ddq, nullptr, true);
  detail::derivativePass(model, data, data.ddq);
  data.ddq_dx = -data.dtau_dx;
  solveMassMatrixRows(model, data, data.ddq_dx);
  data.ddq_dtau.setIdentity();
  solveMassMatrixRows(model, data, data.ddq_dtau);
  data.Minv = data.ddq_dtau;
  detail::endGuardedCall(data, q, v, tau, data.ddq, data.ddq_dx, data.ddq_dtau);
}

}  // namespace quadmpc::dynamics
