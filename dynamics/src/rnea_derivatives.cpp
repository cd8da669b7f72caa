// ∂RNEA/∂q and ∂RNEA/∂v in the world frame.
//
// Moving dof m rigidly carries its subtree along the twist J_m, so each world quantity of the
// subtree changes by a cross product with J_m, corrected for the velocity v_p and acceleration
// a_p of the body the subtree hangs from. Summed over a subtree, the body terms collapse into
// three composite quantities (the wrench F, the inertia Ycrb and the Coriolis operator Bcrb,
// B(Y, v)·w = Y·(v × w) - v ×* (Y·w) - w ×* (Y·v)), which gives, with
//   w_m = J_m × v_p,  u_m = J_m × a_p - w_m × v_p,  c_m = J̇_m - J_m × v_p,
//   P_k = Ycrb_k·J_k, Q_k = Bcrb_kᵀ·J_k:
// for m an ancestor of k or on k's body:
//   ∂τ_k/∂q_m = -P_k·u_m + Q_k·w_m,   ∂τ_k/∂v_m = -Q_k·J_m + P_k·c_m,
// and for k a strict ancestor of m (composites taken at m's body):
//   ∂τ_k/∂q_m = J_k·(J_m ×* F_m - Ycrb_m·u_m + Bcrb_m·w_m),
//   ∂τ_k/∂v_m = J_k·(-Bcrb_m·J_m + Ycrb_m·c_m).
// M(j, k) = J_j·P_k comes for free. The passes live in world_passes.cpp.
#include "non_finite_guard.hpp"
#include "quadmpc/dynamics/derivatives.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {
namespace {

void rneaDerivatives(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                     const Eigen::Ref<const VectorX>& v, const Eigen::Ref<const VectorX>& a,
                     const std::vector<Force>* fext) {
  detail::beginGuardedCall(data);
  detail::kinematicsPass(model, data, q, v, true);
  detail::accelerationPass(model, data, v, a, fext, true);
  detail::compositePass(model, data, true, false, a);
  detail::derivativePass(model, data, a);
  detail::endGuardedCall(data, q, v, a, data.tau, data.dtau_dx);
}

}  // namespace

void computeRNEADerivatives(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                            const Eigen::Ref<const VectorX>& v,
                            const Eigen::Ref<const VectorX>& a) {
  rneaDerivatives(model, data, q, v, a, nullptr);
}

void computeRNEADerivatives(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                            const Eigen::Ref<const VectorX>& v, const Eigen::Ref<const VectorX>& a,
                            const std::vector<Force>& fext) {
  rneaDerivatives(model, data, q, v, a, &fext);
}

}  // namespace quadmpc::dynamics
