#pragma once
// The pieces of contact dynamics that its derivatives reuse (internal to dynamics/).
#include "quadmpc/dynamics/contact_dynamics.hpp"

namespace quadmpc::dynamics::detail {

// World-frame kinematics, M (LTDL-factorized), h (data.nle), contact Jacobian rows data.Jc,
// M⁻¹·Jcᵀ, the Cholesky of J·M⁻¹·Jᵀ and the drift γ. with_derivative_terms prepares what
// the derivative pass needs as well. Given τ, the free acceleration M⁻¹·(τ - h) (data.a_free)
// comes out of the same solve; solveContactSystem must then be called with that τ.
void prepareContactSystem(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                          const Eigen::Ref<const VectorX>& v, const ContactSet& contacts,
                          bool with_derivative_terms,
                          const Eigen::Ref<const VectorX>* tau = nullptr);

// a (data.ddq) and λ (data.lambda) from a prepared system and τ.
void solveContactSystem(const Model& model, Data& data, const Eigen::Ref<const VectorX>& tau,
                        const ContactSet& contacts);

// data.fext from data.lambda: the contact forces as body-frame wrenches on their bodies.
void contactWrenches(const Model& model, Data& data, const ContactSet& contacts);

// For forces with world directions (LocalWorldAligned), corrects data.dtau_dx's ∂q half: the
// derivative pass treats external forces as turning with their bodies.
void correctWorldAlignedForces(const Model& model, Data& data, const ContactSet& contacts);

// From data.dtau_dx (∂ of M·a + h - Jᵀ·λ) and data.dgamma_dx (∂ of the contact rows), the
// KKT derivative solve into data.ddq_dx and data.dlambda_dx.
void solveContactDerivative(const Model& model, Data& data, const ContactSet& contacts);

}  // namespace quadmpc::dynamics::detail
