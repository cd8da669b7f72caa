// Derivatives of the velocity jump at touchdown. With Δv = v⁺ - v⁻ and w = v⁺ + e·v⁻,
//   [M Jᵀ; J 0]·[∂v⁺; -∂Λ] = -[∂(M·Δv - Jᵀ·Λ)/∂q; ∂(J·w)/∂q]   (Δv, Λ, w held),
// where ∂(M·Δv)/∂q is the RNEA derivative at zero velocity and gravity with q̈ = Δv, and
// ∂(J·w)/∂q the contact points' velocity derivative for velocity w. Along v⁻ directly:
//   ∂v⁺/∂v⁻ = I - (1 + e)·M⁻¹·Jᵀ·(J·M⁻¹·Jᵀ)⁻¹·J,   ∂Λ/∂v⁻ = -(1 + e)·(J·M⁻¹·Jᵀ)⁻¹·J.
#include "contact_system.hpp"
#include "dense_rows.hpp"
#include "non_finite_guard.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "quadmpc/dynamics/derivatives.hpp"
#include "quadmpc/dynamics/frame_derivatives.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {

void computeImpulseDynamicsDerivatives(const Model& model, Data& data,
                                       const Eigen::Ref<const VectorX>& q,
                                       const Eigen::Ref<const VectorX>& v_before,
                                       const ContactSet& contacts, double restitution) {
  const int nv = model.nv, nr = contacts.rows();
  impulseDynamics(model, data, q, v_before, contacts, restitution);
  detail::contactWrenches(model, data, contacts);
  // ∂(M·Δv - Jᵀ·Λ)/∂q: the world passes at zero velocity (so ov = 0) without gravity.
  VectorX& dv = data.a_free;  // scratch: Δv
  dv = data.ddq - v_before;
  data.tmp_nv.setZero();
  detail::kinematicsPass(model, data, q, data.tmp_nv, true);
  detail::accelerationPass(model, data, data.tmp_nv, dv, &data.fext, true, false);
  detail::compositePass(model, data, true, false, dv);
  detail::derivativePass(model, data, dv);
  detail::correctWorldAlignedForces(model, data, contacts);
  // ∂(J·w)/∂q: contact point velocities for w = v⁺ + e·v⁻.
  VectorX& w = data.tmp_nv;
  w = data.ddq + restitution * v_before;
  detail::kinematicsPass(model, data, q, w, false);
  for (int c = 0; c < contacts.count; ++c) {
    getFramePointVelocityDerivatives(model, data, contacts.contacts[c].frame, contacts.frame,
                                     data.dpoint);
    data.dgamma_dx.middleRows<3>(3 * c) = data.dpoint;
  }
  detail::solveContactDerivative(model, data, contacts);  // fills the ∂/∂q halves (and junk ∂v)
  // ∂/∂v⁻ from the closed forms.
  auto dlambda_dv = data.dlambda_dx.topRightCorner(nr, nv);
  dlambda_dv = -(1.0 + restitution) * data.Jc.topRows(nr);
  detail::choleskySolveRows(data.JMinvJt_chol, dlambda_dv);
  auto dvplus_dv = data.ddq_dx.rightCols(nv);
  dvplus_dv.setIdentity();
  dvplus_dv.noalias() += data.MinvJcT.leftCols(nr) * dlambda_dv;
  // Leave the kinematics at the state (q, v⁻), as impulseDynamics does, for whoever reads the
  // velocities next (costs on the same knot).
  detail::kinematicsPass(model, data, q, v_before, false);
  detail::endGuardedCall(data, q, v_before, data.ddq, data.ddq_dx, data.dlambda_dx.topRows(nr));
}

}  // namespace quadmpc::dynamics
