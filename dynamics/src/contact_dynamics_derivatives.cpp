// Derivatives of contact forward dynamics (see derivatives.hpp for the KKT differentiation).
#include <algorithm>

#include "contact_system.hpp"
#include "dense_rows.hpp"
#include "mass_solves.hpp"
#include "non_finite_guard.hpp"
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
// product rule. With r = (ω - ω_p, ...) and s = (α - α_p, ...) the terms in ω and α of the foot
// cancel in pairs (dp × ω + ω × dp = 0), which leaves
//   ∂ṗ/∂q_m = J_m,ang × r(p) + ω_p × dp,   dp = J_m(p) = ∂p/∂q_m,
// and likewise α_p × dp in the acceleration: a root dof (at rest parent) needs eight cross
// products, and a translation of the base (J_m,ang = 0) none.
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
  // What the local frame's turning multiplies (zero in LocalWorldAligned).
  const Vector3 turned =
      local ? Vector3(a_pt + kd * v_pt + kp * (p - pc.reference)) : Vector3::Zero();
  const Matrix3 Rt = oMf.R.transpose();
  auto rows = data.dgamma_dx.middleRows<3>(3 * c);
  rows.setZero();
  // r and s at p for the body the current dof hangs from, and that body's ω_p, α_p; the dofs of
  // one joint share them.
  int r_body = -2;
  bool at_rest = true;  // the parent is the world
  Vector3 r_pt = v_pt, r_w = omega, s_pt = oa_pt, w_p = Vector3::Zero(), al_p = Vector3::Zero();
  for (int m = model.lastDofOnPath(body); m >= 0; m = model.dof_parent[m]) {
    const int parent = model.bodies[model.dof_body[m]].parent;
    if (parent != r_body) {  // a root dof hangs from the world, at rest: r = v, s = a
      r_body = parent;
      at_rest = parent < 0;
      r_pt = v_pt;
      r_w = omega;
      s_pt = oa_pt;
      if (!at_rest) {
        const Motion& vp = data.ov[parent];
        const Motion& ap = data.oa_gf[parent];
        w_p = vp.tail<3>();
        al_p = ap.tail<3>();
        r_w -= w_p;
        r_pt -= vp.head<3>() + w_p.cross(p);
        s_pt -= ap.head<3>() + g + al_p.cross(p);
      }
    }
    const Vector3 jw = data.J.col(m).tail<3>();
    const Vector3 dJw = data.dJ.col(m).tail<3>();
    Vector3 col_q, col_v;
    if (at_rest && jw.isZero(0.0)) {
      // A translation of the whole robot: the point moves along dp and nothing else changes.
      const Vector3 dp = data.J.col(m).head<3>();
      col_q = kp * dp;
      col_v = data.dJ.col(m).head<3>() + dJw.cross(p) + kd * dp;
    } else {
      const Vector3 dp = data.J.col(m).head<3>() + jw.cross(p);  // J_m at p: ∂p/∂q_m
      Vector3 dvel = jw.cross(r_pt);                             // ∂ṗ/∂q_m
      const Vector3 dv_w = jw.cross(r_w);                        // ∂ω/∂q_m
      col_q = jw.cross(s_pt);
      if (!at_rest) {
        // W = J_m × v_p is data.dW.
        const Vector3 W_w = data.dW.col(m).tail<3>();
        const Vector3 W_pt = data.dW.col(m).head<3>() + W_w.cross(p);
        dvel += w_p.cross(dp);
        col_q += al_p.cross(dp) - W_w.cross(r_pt) - W_pt.cross(r_w);
      }
      // ∂(a(p) + ω × ṗ)/∂q_m, and ∂/∂v_m: J̇_m at p plus ∂v/∂v_m = J_m, through a(p), ω × ṗ.
      col_q += dv_w.cross(v_pt) + omega.cross(dvel) + kd * dvel + kp * dp - jw.cross(turned);
      col_v = dvel + data.dJ.col(m).head<3>() + dJw.cross(p) + jw.cross(v_pt) + kd * dp;
    }
    if (local) {
      col_q = Rt * col_q;
      col_v = Rt * col_v;
    }
    rows.col(m) = col_q;
    rows.col(nv + m) = col_v;
  }
}

// L ← -(G + Jc·Z), G the derivative rows of the contact constraint: each contact row sees only
// the dofs on its foot's path, walked in runs; the first run starts from G's row, the last one
// applies the sign.
QUADMPC_SIMD_CLONES
void negatedConstraintRows(const Model& model, const Data& data, const ContactSet& contacts,
                           const AlignedRowMatrix& G, const AlignedRowMatrix& Z,
                           Eigen::Ref<RowMatrixX> L) {
  const Eigen::Index jld = data.Jc.outerStride(), zld = Z.outerStride(), n = L.cols();
  const int* parent = model.dof_parent.data();
  const int* run_start = data.dof_run_start.data();
  for (int c = 0; c < contacts.count; ++c) {
    const int last = model.lastDofOnPath(model.frames[contacts.contacts[c].frame].body);
    for (int r = 3 * c; r < 3 * c + 3; ++r) {
      double* y = L.data() + r * L.outerStride();
      const double* y0 = G.data() + r * G.outerStride();
      if (last < 0) {  // a contact on a body no dof moves
        for (Eigen::Index j = 0; j < n; ++j) y[j] = -y0[j];
        continue;
      }
      for (int hi = last, lo; hi >= 0; hi = parent[lo], y0 = y) {
        lo = run_start[hi];
        const detail::RowRun path{Z.data() + lo * zld, zld, data.Jc.data() + lo * jld + r, jld,
                                  hi - lo + 1};
        detail::combineRowsFrom<true>(y, y0, path, n, parent[lo] < 0 ? -1.0 : 1.0);
      }
    }
  }
}

}  // namespace

namespace detail {

QUADMPC_SIMD_CLONES
void correctWorldAlignedForces(const Model& model, Data& data, const ContactSet& contacts) {
  if (contacts.frame == ReferenceFrame::Local || contacts.count == 0) return;
  // λ keeps its world direction while the bodies turn: remove the turning the RNEA derivatives
  // assumed, -Jcᵀ·[λ]×·J_ang per contact. The turned directions λ_c × J_m,ang go to the rows
  // of data.force_turn, zero off each foot's path; then each row k of dtau_dx takes one sweep
  // over the contacts whose path holds k, with the coefficients Jc(·, k) (zero for a contact in
  // between whose path does not: Jc is zero off the paths).
  const int nv = model.nv, nr = contacts.rows();
  const int* parent = model.dof_parent.data();
  const Eigen::Index jld = data.Jc.outerStride(), dld = data.dtau_dx.outerStride();
  const Eigen::Index tld = data.force_turn.outerStride();
  double* turn = data.force_turn.data();
  data.force_turn.topRows(nr).leftCols(nv).setZero();
  for (int c = 0; c < contacts.count; ++c) {
    const int last = model.lastDofOnPath(model.frames[contacts.contacts[c].frame].body);
    const Vector3 lambda = data.lambda.segment<3>(3 * c);
    double* rows = turn + 3 * c * tld;
    for (int m = last; m >= 0; m = parent[m]) {
      const Vector3 t = lambda.cross(data.J.col(m).tail<3>());
      rows[m] = t.x();
      rows[tld + m] = t.y();
      rows[2 * tld + m] = t.z();
    }
  }
  // The sweeps run over whole packs of four: past column nv they read force_turn's zero
  // padding and leave the ∂v half of dtau_dx unchanged, which spares the column-by-column tail.
  const Eigen::Index width = std::min<Eigen::Index>((nv + 3) / 4 * 4, 2 * nv);
  int feet[kMaxContacts];
  for (int c = 0; c < contacts.count; ++c) feet[c] = model.frames[contacts.contacts[c].frame].body;
  for (int k = 0; k < nv; ++k) {
    const int owner = model.dof_body[k], owner_end = model.bodies[owner].subtree_end;
    int first = -1, last = -1;
    for (int c = 0; c < contacts.count; ++c) {
      if (owner <= feet[c] && feet[c] < owner_end) {  // k moves the foot
        if (first < 0) first = c;
        last = c;
      }
    }
    if (first < 0) continue;
    const detail::RowRun directions{turn + 3 * first * tld, tld,
                                    data.Jc.data() + k * jld + 3 * first, 1,
                                    3 * (last - first + 1)};
    detail::combineRows(data.dtau_dx.data() + k * dld, directions, width);
  }
}

void solveContactDerivative(const Model& model, Data& data, const ContactSet& contacts) {
  // With R1 = -∂ID and R2 = -∂α: Z = M⁻¹·R1, Y = (J·M⁻¹·Jᵀ)⁻¹·(J·Z - R2), ∂a = Z - M⁻¹·Jᵀ·Y,
  // ∂λ = -Y. Everything is row-major, so each step is a sweep of row combinations (dense_rows),
  // and J is applied through its branch sparsity (a foot row only sees the base and its own
  // leg). The signs ride on the sweeps: ∂λ = (J·M⁻¹·Jᵀ)⁻¹·(-(∂α + J·Z)), ∂a = Z + M⁻¹·Jᵀ·∂λ, and
  // the right-hand sides are read in place (data.dtau_dx and data.dgamma_dx are kept).
  const int nr = contacts.rows();
  AlignedRowMatrix& Z = data.ddq_dx;
  solveMassMatrixRowsNegated(model, data, data.dtau_dx, Z);
  if (nr == 0) return;
  auto dlambda = data.dlambda_dx.topRows(nr);
  negatedConstraintRows(model, data, contacts, data.dgamma_dx, Z, dlambda);
  choleskySolveRows(data.JMinvJt_chol, dlambda);
  detail::addProductRows(data.MinvJcT.leftCols(nr), dlambda, Z);
}

}  // namespace detail

void computeContactDynamicsDerivatives(const Model& model, Data& data,
                                       const Eigen::Ref<const VectorX>& q,
                                       const Eigen::Ref<const VectorX>& v,
                                       const Eigen::Ref<const VectorX>& tau,
                                       const ContactSet& contacts, int first_tau_column) {
  const int nr = contacts.rows();
  const int nt = model.nv - first_tau_column;  // the ∂/∂τ columns asked for
  detail::beginGuardedCall(data);
  detail::prepareContactSystem(model, data, q, v, contacts, true, &tau);
  detail::solveContactSystem(model, data, tau, contacts);
  detail::contactWrenches(model, data, contacts);
  // ∂(RNEA - Jᵀλ) with λ riding on the bodies, at the solution acceleration; the composites
  // and velocity terms from the preparation do not depend on q̈ and are reused.
  detail::accelerationPass(model, data, v, data.ddq, &data.fext, true);
  detail::derivativePass(model, data, data.ddq);
  detail::correctWorldAlignedForces(model, data, contacts);
  for (int c = 0; c < contacts.count; ++c) contactRowDerivatives(model, data, contacts, c);
  detail::solveContactDerivative(model, data, contacts);
  // ∂/∂τ: R1 = I, R2 = 0, for the columns from first_tau_column on (signs as above).
  auto Zt = data.ddq_dtau.rightCols(nt);
  Zt.setZero();
  for (int k = 0; k < nt; ++k) Zt(first_tau_column + k, k) = 1.0;  // [0; I]
  solveMassMatrixRows(model, data, Zt);
  if (nr > 0) {
    auto dlambda_t = data.dlambda_dtau.topRightCorner(nr, nt);
    dlambda_t = -data.MinvJcT.bottomLeftCorner(nt, nr).transpose();
    detail::choleskySolveRows(data.JMinvJt_chol, dlambda_t);
    detail::addProductRows(data.MinvJcT.leftCols(nr), dlambda_t, Zt);
  }
  // ∂λ and ∂/∂τ enter ddq_dx (through the KKT solve) or share its factors: its check covers them.
  detail::endGuardedCall(data, q, v, tau, data.ddq, data.ddq_dx);
}

}  // namespace quadmpc::dynamics
