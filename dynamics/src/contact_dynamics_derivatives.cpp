// Derivatives of contact forward dynamics (see derivatives.hpp for the KKT differentiation).
#include "contact_system.hpp"
#include "dense_rows.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "quadmpc/dynamics/derivatives.hpp"
#include "world_passes.hpp"

namespace quadmpc::dynamics {

// The contact forces λ as wrenches on their bodies (body frame), for RNEA with fext.
void detail::contactWrenches(const Model& model, Data& data, const ContactSet& contacts) {
  for (auto& f : data.fext) f.setZero();
  for (int c = 0; c < contacts.count; ++c) {
    const int frame = contacts.contacts[c].frame;
    const int body = model.frames[frame].body;
    const SE3& oMf = data.oMf[frame];
    Vector3 force = data.lambda.segment<3>(3 * c);
    if (contacts.frame == ReferenceFrame::Local) force = oMf.R * force;
    Force world;
    world.head<3>() = force;
    world.tail<3>() = oMf.p.cross(force);
    data.fext[body] += data.oMi[body].actInvForce(world);
  }
}

namespace {

// Rows 3c..3c+2 of ∂(J·a + γ)/∂(q, v) for contact c: the point's classical acceleration at
// fixed a, plus the Baumgarte terms kp·(p - p_ref) + kd·ṗ (in the contact's frame).
//
// The same derivatives as getFramePointAccelerationDerivatives and
// getFramePointVelocityDerivatives (frame_derivatives.cpp), fused, with every twist taken at the
// contact point p: the motion cross product commutes with the shift, (A × B)_p = A_p × B_p, so
// each point velocity falls out of the cross products without a separate shift. Moving dof m
// carries the foot's body along J_m relative to the body the dof hangs from (velocity v_p,
// true acceleration a_p); with r = v - v_p and s = a - a_p of the foot's body:
//   ∂v/∂q_m = J_m × r,  ∂a/∂q_m = J_m × s - (J_m × v_p) × r,  ∂a/∂v_m = J_m × r + J̇_m,
// and the point's velocity ṗ = v(p) and classical acceleration a(p) + ω × ṗ follow by the
// product rule.
QUADMPC_SIMD_CLONES
void contactRowDerivatives(const Model& model, Data& data, const ContactSet& contacts, int c) {
  const PointContact& pc = contacts.contacts[c];
  const int nv = model.nv;
  const int body = model.frames[pc.frame].body;
  const SE3& oMf = data.oMf[pc.frame];
  const Vector3& p = oMf.p;
  const bool local = contacts.frame == ReferenceFrame::Local;
  const double kp = contacts.kp, kd = contacts.kd;
  // The foot body's velocity and true acceleration at p; the passes keep the acceleration offset
  // by gravity, [-g; 0]. (Read in place from data: a local 6-vector read back by halves
  // straddles its own stores, which defeats store forwarding.)
  const Vector3& g = model.gravity;
  const Vector3 omega = data.ov[body].tail<3>();
  const Vector3 v_pt = data.ov[body].head<3>() + omega.cross(p);
  const Vector3 alpha = data.oa_gf[body].tail<3>();
  const Vector3 oa_pt = data.oa_gf[body].head<3>() + g + alpha.cross(p);
  const Vector3 a_pt = oa_pt + omega.cross(v_pt);
  const Vector3 error = p - pc.reference;
  const Matrix3 Rt = oMf.R.transpose();
  auto rows = data.dgamma_dx.middleRows<3>(3 * c);
  rows.setZero();
  // r and s at p for the body the current dof hangs from; the dofs of one joint share it.
  int r_body = -2;
  Vector3 r_pt = v_pt, r_w = omega, s_pt = oa_pt, s_w = alpha;
  for (int m = model.lastDofOnPath(body); m >= 0; m = model.dof_parent[m]) {
    const int parent = model.bodies[model.dof_body[m]].parent;
    if (parent != r_body) {  // a root dof hangs from the world, at rest: r = v, s = a
      r_body = parent;
      r_pt = v_pt;
      r_w = omega;
      s_pt = oa_pt;
      s_w = alpha;
      if (parent >= 0) {
        const Motion& vp = data.ov[parent];
        const Motion& ap = data.oa_gf[parent];
        r_w -= vp.tail<3>();
        r_pt -= vp.head<3>() + vp.tail<3>().cross(p);
        s_w -= ap.tail<3>();
        s_pt -= ap.head<3>() + g + ap.tail<3>().cross(p);
      }
    }
    const Vector3 jw = data.J.col(m).tail<3>();
    const Vector3 dp = data.J.col(m).head<3>() + jw.cross(p);  // J_m at p: ∂p/∂q_m
    // ∂v/∂q_m = J_m × r and the linear part of ∂a/∂q_m, at p; W = J_m × v_p is data.dW.
    const Vector3 dv_pt = jw.cross(r_pt) + dp.cross(r_w), dv_w = jw.cross(r_w);
    Vector3 da_pt = jw.cross(s_pt) + dp.cross(s_w);
    if (parent >= 0) {
      const Vector3 W_w = data.dW.col(m).tail<3>();
      const Vector3 W_pt = data.dW.col(m).head<3>() + W_w.cross(p);
      da_pt -= W_w.cross(r_pt) + W_pt.cross(r_w);
    }
    const Vector3 w_dp = omega.cross(dp);
    const Vector3 dpoint_vel = dv_pt + w_dp;  // ∂ṗ/∂q_m
    // ∂(a(p) + ω × ṗ)/∂q_m: the shift of a moves with p too (α × ∂p), ω and ṗ change.
    Vector3 col_q = da_pt + alpha.cross(dp) + dv_w.cross(v_pt) + omega.cross(dpoint_vel);
    // ∂/∂v_m: J̇_m at p plus ∂v/∂v_m = J_m, through a(p), ω × ṗ.
    const Vector3 dJw = data.dJ.col(m).tail<3>();
    Vector3 col_v = dv_pt + data.dJ.col(m).head<3>() + dJw.cross(p) + jw.cross(v_pt) + w_dp;
    col_q += kd * dpoint_vel + kp * dp;
    col_v += kd * dp;
    if (local) {
      // The frame's axes turn with J_m too: -ω_m × (the world-axes vector), then Rᵀ.
      col_q -= jw.cross(a_pt + kd * v_pt + kp * error);
      col_q = Rt * col_q;
      col_v = Rt * col_v;
    }
    rows.col(m) = col_q;
    rows.col(nv + m) = col_v;
  }
}

// Y += Jc·Z over the rows of each contact, touching only the dofs on its foot's path.
QUADMPC_SIMD_CLONES
void applyContactJacobian(const Model& model, const Data& data, const ContactSet& contacts,
                          const RowMatrixX& Z, Eigen::Ref<RowMatrixX> Y) {
  const Eigen::Index jld = data.Jc.outerStride(), zld = Z.outerStride();
  for (int c = 0; c < contacts.count; ++c) {
    const int body = model.frames[contacts.contacts[c].frame].body;
    const int* parent = model.dof_parent.data();
    for (int hi = model.lastDofOnPath(body), lo; hi >= 0; hi = parent[lo]) {
      lo = detail::runStart(parent, hi);
      for (int r = 3 * c; r < 3 * c + 3; ++r) {
        const detail::RowRun path{Z.data() + lo * zld, zld, data.Jc.data() + lo * jld + r, jld,
                                  hi - lo + 1};
        detail::combineRows<true>(Y.data() + r * Y.outerStride(), path, Y.cols());
      }
    }
  }
}

}  // namespace

namespace detail {

QUADMPC_SIMD_CLONES
void correctWorldAlignedForces(const Model& model, Data& data, const ContactSet& contacts) {
  if (contacts.frame == ReferenceFrame::Local) return;
  // λ keeps its world direction while the bodies turn: remove the turning the RNEA derivatives
  // assumed, -Jcᵀ·[λ]×·J_ang per contact.
  // Row by row of dtau_dx along the foot's path, with the turned directions λ × J_m,ang of the
  // path's columns kept in the scratch data.dpoint (3 doubles per dof).
  const int* parent = model.dof_parent.data();
  const Eigen::Index jld = data.Jc.outerStride(), dld = data.dtau_dx.outerStride();
  double* turn = data.dpoint.data();
  for (int c = 0; c < contacts.count; ++c) {
    const int last = model.lastDofOnPath(model.frames[contacts.contacts[c].frame].body);
    const Vector3 lambda = data.lambda.segment<3>(3 * c);
    for (int m = last; m >= 0; m = parent[m]) {
      Eigen::Map<Vector3>(turn + 3 * m) = lambda.cross(data.J.col(m).tail<3>());
    }
    for (int k = last; k >= 0; k = parent[k]) {
      const double* jc = data.Jc.data() + k * jld + 3 * c;
      const double j0 = jc[0], j1 = jc[1], j2 = jc[2];
      double* row = data.dtau_dx.data() + k * dld;
      for (int m = last; m >= 0; m = parent[m]) {
        const double* t = turn + 3 * m;
        row[m] -= j0 * t[0] + j1 * t[1] + j2 * t[2];
      }
    }
  }
}

void solveContactDerivative(const Model& model, Data& data, const ContactSet& contacts) {
  // With R1 = -∂ID and R2 = -∂α: Z = M⁻¹·R1, Y = (J·M⁻¹·Jᵀ)⁻¹·(J·Z - R2), ∂a = Z - M⁻¹·Jᵀ·Y,
  // ∂λ = -Y. Everything is row-major, so each step is a sweep of row combinations (dense_rows), and
  // J is applied through its branch sparsity (a foot row only sees the base and its own leg).
  const int nr = contacts.rows();
  RowMatrixX& Z = data.ddq_dx;
  Z = -data.dtau_dx;
  solveMassMatrixRows(model, data, Z);
  if (nr == 0) return;
  auto Y = data.dlambda_dx.topRows(nr);
  Y = data.dgamma_dx.topRows(nr);
  applyContactJacobian(model, data, contacts, Z, Y);
  choleskySolveRows(data.JMinvJt_llt.matrixLLT(), Y);
  detail::subtractProductRows(data.MinvJcT.leftCols(nr), Y, Z);
  Y = -Y;
}

}  // namespace detail

void computeContactDynamicsDerivatives(const Model& model, Data& data,
                                       const Eigen::Ref<const VectorX>& q,
                                       const Eigen::Ref<const VectorX>& v,
                                       const Eigen::Ref<const VectorX>& tau,
                                       const ContactSet& contacts, int first_tau_column) {
  const int nr = contacts.rows();
  const int nt = model.nv - first_tau_column;  // the ∂/∂τ columns asked for
  detail::prepareContactSystem(model, data, q, v, contacts, true);
  detail::solveContactSystem(model, data, tau, contacts);
  detail::contactWrenches(model, data, contacts);
  // ∂(RNEA - Jᵀλ) with λ riding on the bodies, at the solution acceleration; the composites
  // and velocity terms from the preparation do not depend on q̈ and are reused.
  detail::accelerationPass(model, data, v, data.ddq, &data.fext, true);
  detail::derivativePass(model, data, data.ddq);
  detail::correctWorldAlignedForces(model, data, contacts);
  for (int c = 0; c < contacts.count; ++c) contactRowDerivatives(model, data, contacts, c);
  detail::solveContactDerivative(model, data, contacts);
  // ∂/∂τ: R1 = I, R2 = 0, for the columns from first_tau_column on.
  auto Zt = data.ddq_dtau.rightCols(nt);
  Zt.setZero();
  Zt.bottomRows(nt).setIdentity();
  solveMassMatrixRows(model, data, Zt);
  if (nr == 0) return;
  auto Yt = data.dlambda_dtau.topRightCorner(nr, nt);
  Yt = data.MinvJcT.bottomLeftCorner(nt, nr).transpose();
  detail::choleskySolveRows(data.JMinvJt_llt.matrixLLT(), Yt);
  detail::subtractProductRows(data.MinvJcT.leftCols(nr), Yt, Zt);
  Yt = -Yt;
}

}  // namespace quadmpc::dynamics
