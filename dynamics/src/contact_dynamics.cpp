#include "quadmpc/dynamics/contact_dynamics.hpp"

#include <algorithm>
#include <stdexcept>

#include "contact_system.hpp"
#include "dense_rows.hpp"
#include "non_finite_guard.hpp"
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
      lo = data.dof_run_start[hi];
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
                          bool with_derivative_terms, const Eigen::Ref<const VectorX>* tau) {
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
    // The translation Jacobian of the contact point, as getFrameTranslationJacobian gives it,
    // from the placement just updated.
    auto Jc_rows = data.Jc.middleRows<3>(3 * c);
    Jc_rows.setZero();
    for (int k = model.lastDofOnPath(body); k >= 0; k = model.dof_parent[k]) {
      const Vector3 at_p = data.J.col(k).head<3>() + data.J.col(k).tail<3>().cross(oMf.p);
      if (contacts.frame == ReferenceFrame::Local) {
        Jc_rows.col(k).noalias() = oMf.R.transpose() * at_p;
      } else {
        Jc_rows.col(k) = at_p;
      }
    }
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
  // M⁻¹·Jcᵀ, and with τ given M⁻¹·(τ - h) in the next column: the solve sweeps whole packs of
  // four columns, so the free acceleration rides along instead of taking one-column sweeps.
  // Columns up to the pack's end are zeroed (they are solved too, and must stay finite).
  const bool with_free = tau != nullptr && nr < kMaxContactRows;
  const int width = with_free ? std::min((nr + 4) / 4 * 4, kMaxContactRows) : nr;
  data.MinvJcT.leftCols(nr) = data.Jc.topRows(nr).transpose();
  if (with_free) {
    data.MinvJcT.middleCols(nr, width - nr).setZero();
    data.MinvJcT.col(nr) = *tau - data.nle;
  }
  solveMassMatrixRows(model, data, data.MinvJcT.leftCols(width));
  data.free_acceleration_solved = with_free;
  if (with_free) data.a_free = data.MinvJcT.col(nr);
  delassusFromPaths(model, data, contacts);
  data.JMinvJt.diagonal().array() += contacts.damping;
  data.contact_solve_ok = true;
  if (nr > 0) {
    data.JMinvJt_chol = data.JMinvJt;
    data.contact_solve_ok = choleskyFactorize(data.JMinvJt_chol);
  }
}

QUADMPC_SIMD_CLONES
void solveContactSystem(const Model& model, Data& data, const Eigen::Ref<const VectorX>& tau,
                        const ContactSet& contacts) {
  const int nr = contacts.rows(), nv = model.nv;
  if (!data.free_acceleration_solved) {
    // The vectors go through the same row kernels as the derivative solves (one column wide):
    // Eigen's general matrix-vector paths cost more in set-up than in arithmetic at these sizes.
    data.a_free = tau - data.nle;
    solveMassMatrixRows(model, data, Eigen::Map<RowMatrixX>(data.a_free.data(), nv, 1));
  }
  data.ddq = data.a_free;
  data.lambda.resize(nr);
  if (nr == 0) return;
  // λ = -(J·M⁻¹·Jᵀ)⁻¹·(γ + J·a_free), then a = a_free + M⁻¹·Jᵀ·λ. Jc is column-major, so J·a
  // is a sum of its (contiguous) columns.
  const RowRun columns{data.Jc.data(), data.Jc.outerStride(), data.a_free.data(), 1, nv};
  combineRowsFrom<true>(data.lambda.data(), data.gamma.data(), columns, nr, -1.0);
  choleskySolveRows(data.JMinvJt_chol, Eigen::Map<RowMatrixX>(data.lambda.data(), nr, 1));
  const double* minv_jt = data.MinvJcT.data();
  const Eigen::Index ld = data.MinvJcT.outerStride();
  for (int i = 0; i < nv; ++i) {
    double sum = data.ddq[i];
    for (int r = 0; r < nr; ++r) sum += minv_jt[i * ld + r] * data.lambda[r];
    data.ddq[i] = sum;
  }
}

}  // namespace detail

const VectorX& contactDynamics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                               const Eigen::Ref<const VectorX>& v,
                               const Eigen::Ref<const VectorX>& tau, const ContactSet& contacts) {
  detail::beginGuardedCall(data);
  detail::prepareContactSystem(model, data, q, v, contacts, false, &tau);
  detail::solveContactSystem(model, data, tau, contacts);
  detail::endGuardedCall(data, q, v, tau, data.ddq);
  return data.ddq;
}

const VectorX& impulseDynamics(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                               const Eigen::Ref<const VectorX>& v_before,
                               const ContactSet& contacts, double restitution) {
  const int nr = contacts.rows();
  detail::beginGuardedCall(data);
  detail::prepareContactSystem(model, data, q, v_before, contacts, false);
  // Λ = -(J·M⁻¹·Jᵀ)⁻¹·(1 + e)·J·v⁻, then v⁺ = v⁻ + M⁻¹·Jᵀ·Λ.
  data.lambda.resize(nr);
  data.ddq = v_before;
  if (nr > 0) {
    data.lambda.noalias() = -(1.0 + restitution) * (data.Jc.topRows(nr) * v_before);
    detail::choleskySolveRows(data.JMinvJt_chol, Eigen::Map<RowMatrixX>(data.lambda.data(), nr, 1));
    data.ddq.noalias() += data.MinvJcT.leftCols(nr) * data.lambda;
  }
  detail::endGuardedCall(data, q, v_before, data.ddq);
  return data.ddq;
}

}  // namespace quadmpc::dynamics
