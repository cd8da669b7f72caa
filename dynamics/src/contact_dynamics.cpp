#include "quadmpc/dynamics/contact_dynamics.hpp"

#include <stdexcept>

#include "contact_system.hpp"
#include "dense_rows.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {

void ContactSet::add(int frame_id, const Vector3& reference) {
  if (count >= kMaxContacts) {
    throw std::length_error("ContactSet: more than " + std::to_string(kMaxContacts) + " contacts");
  }
  contacts[count++] = {frame_id, reference};
}

namespace detail {
namespace {

// J·M⁻¹·Jᵀ from M⁻¹·Jᵀ, with each contact row of J over its foot's path only. The matrix is
// symmetric, so its row r, J_r·(M⁻¹·Jᵀ), is written as its (contiguous) column r.
QUADMPC_SIMD_CLONES
void delassusFromPaths(const Model& model, Data& data, const ContactSet& contacts) {
  const int nr = contacts.rows();
  data.JMinvJt.resize(nr, nr);
  data.JMinvJt.setZero();
  const int* parent = model.dof_parent.data();
  const Eigen::Index jld = data.Jc.outerStride(), mld = data.MinvJcT.outerStride();
  for (int c = 0; c < contacts.count; ++c) {
    const int last = model.lastDofOnPath(model.frames[contacts.contacts[c].frame].body);
    for (int hi = last, lo; hi >= 0; hi = parent[lo]) {
      lo = runStart(parent, hi);
      for (int r = 3 * c; r < 3 * c + 3; ++r) {
        const RowRun path{data.MinvJcT.data() + lo * mld, mld, data.Jc.data() + lo * jld + r, jld,
                          hi - lo + 1};
        combineRows<true>(data.JMinvJt.data() + r * data.JMinvJt.outerStride(), path, nr);
      }
    }
  }
}

}  // namespace

void prepareContactSystem(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                          const Eigen::Ref<const VectorX>& v, const ContactSet& contacts,
                          bool with_derivative_terms) {
  // One world-frame sweep at q̈ = 0 gives M, h = C·v + g and the drift accelerations J̇·v.
  kinematicsPass(model, data, q, v, with_derivative_terms);
  data.tmp_nv.setZero();
  accelerationPass(model, data, v, data.tmp_nv, nullptr, false);
  compositePass(model, data, with_derivative_terms, true, data.tmp_nv);
  data.nle = data.tau;
  factorizeMassMatrix(model, data);

  const int nr = contacts.rows();
  data.gamma.resize(nr);
  const Motion g_world = worldGravityOffset(model);
  for (int c = 0; c < contacts.count; ++c) {
    const PointContact& pc = contacts.contacts[c];
    const int body = model.frames[pc.frame].body;
    const SE3& oMf = updateFramePlacement(model, data, pc.frame);
    getFrameTranslationJacobian(model, data, pc.frame, contacts.frame,
                                data.Jc.middleRows<3>(3 * c));
    // Classical acceleration of the contact point with q̈ = 0, and its velocity (world).
    const Motion& ov = data.ov[body];
    const Motion oa = data.oa_gf[body] - g_world;
    const Vector3 v_pt = ov.head<3>() + ov.tail<3>().cross(oMf.p);
    Vector3 gamma = oa.head<3>() + oa.tail<3>().cross(oMf.p) + ov.tail<3>().cross(v_pt);
    if (contacts.kp != 0.0) gamma += contacts.kp * (oMf.p - pc.reference);
    if (contacts.kd != 0.0) gamma += contacts.kd * v_pt;
    if (contacts.frame == ReferenceFrame::Local) gamma = oMf.R.transpose() * gamma;
    data.gamma.segment<3>(3 * c) = gamma;
  }
  auto MinvJt = data.MinvJcT.leftCols(nr);
  MinvJt = data.Jc.topRows(nr).transpose();
  solveMassMatrixRows(model, data, MinvJt);
  delassusFromPaths(model, data, contacts);
  data.JMinvJt.diagonal().array() += contacts.damping;
  data.contact_solve_ok = true;
  if (nr > 0) {
    data.JMinvJt_llt.compute(data.JMinvJt);
    data.contact_solve_ok = data.JMinvJt_llt.info() == Eigen::Success;
  }
}

void solveContactSystem(const Model& model, Data& data, const Eigen::Ref<const VectorX>& tau,
                        const ContactSet& contacts) {
  const int nr = contacts.rows();
  data.a_free = tau - data.nle;
  solveMassMatrix(model, data, data.a_free);
  data.ddq = data.a_free;
  data.lambda.resize(nr);
  if (nr == 0) return;
  // λ = -(J·M⁻¹·Jᵀ)⁻¹·(γ + J·a_free), then a = a_free + M⁻¹·Jᵀ·λ.
  data.lambda.noalias() = -data.gamma;
  data.lambda.noalias() -= data.Jc.topRows(nr) * data.a_free;
  data.JMinvJt_llt.solveInPlace(data.lambda);
  data.ddq.noalias() += data.MinvJcT.leftCols(nr) * data.lambda;
}

}  // namespace detail

const VectorX& contactDynamics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                               const Eigen::Ref<const VectorX>& v,
                               const Eigen::Ref<const VectorX>& tau, const ContactSet& contacts) {
  detail::prepareContactSystem(model, data, q, v, contacts, false);
  detail::solveContactSystem(model, data, tau, contacts);
  return data.ddq;
}

const VectorX& impulseDynamics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                               const Eigen::Ref<const VectorX>& v_before,
                               const ContactSet& contacts, double restitution) {
  const int nr = contacts.rows();
  detail::prepareContactSystem(model, data, q, v_before, contacts, false);
  // Λ = -(J·M⁻¹·Jᵀ)⁻¹·(1 + e)·J·v⁻, then v⁺ = v⁻ + M⁻¹·Jᵀ·Λ.
  data.lambda.resize(nr);
  data.ddq = v_before;
  if (nr == 0) return data.ddq;
  data.lambda.noalias() = -(1.0 + restitution) * (data.Jc.topRows(nr) * v_before);
  data.JMinvJt_llt.solveInPlace(data.lambda);
  data.ddq.noalias() += data.MinvJcT.leftCols(nr) * data.lambda;
  return data.ddq;
}

}  // namespace quadmpc::dynamics
