#include "world_passes.hpp"

#include "joint.hpp"
#include "simd_clones.hpp"

namespace quadmpc::dynamics::detail {
namespace {

// a·bᵀ + b·aᵀ - 2·(a·b)·I, which is [a×]·[b×] + [b×]·[a×].
QUADMPC_INLINE Matrix3 symmetricSkewProduct(const Vector3& a, const Vector3& b) {
  Matrix3 out = a * b.transpose();
  out += out.transpose().eval();
  out.diagonal().array() -= 2.0 * a.dot(b);
  return out;
}

// A body's world-frame inertia Y, its velocity-product wrench v ×* (Y·v) and, with derivative
// terms, its Coriolis operator B = Y·[v×] - [v×*]·Y + [(Y·v)×̄], in 3x3 blocks. With the body's
// mass m, world com c, rotational inertia Ī about the world origin and h = Y·v = (h_l, h_a),
// h_l = m·(v_l - c × ω), the blocks of B are
//   [ 0   2·[h_l×]                                   ]
//   [ 0   m·([c×][v_l×] + [v_l×][c×]) + Ī·[ω×] - [ω×]·Ī + [h_a×] ],
// where the left columns vanish: the parts of Y·[v×] and its transpose cancel against [h×̄];
// and -[ω×]·Ī = (Ī·[ω×])ᵀ, Ī being symmetric. About a fifth of the work of the 6x6 product.
QUADMPC_INLINE void worldInertiaTerms(const Inertia& inertia, const SE3& oMi, const Motion& v,
                                      bool with_derivative_terms, Matrix6& Y, Force& bias,
                                      Matrix6& B) {
  const double m = inertia.mass;
  const Vector3 c = oMi.act(inertia.com);
  const Matrix3 Ic = oMi.R * inertia.inertia_com * oMi.R.transpose();
  const Matrix3 mc = m * skew(c);
  Matrix3 I_origin = Ic - m * (c * c.transpose());  // Ic - m·[c×]², as [c×]² = c·cᵀ - |c|²·I
  I_origin.diagonal().array() += m * c.squaredNorm();
  Y.topLeftCorner<3, 3>() = m * Matrix3::Identity();
  Y.topRightCorner<3, 3>() = -mc;
  Y.bottomLeftCorner<3, 3>() = mc;
  Y.bottomRightCorner<3, 3>() = I_origin;
  const Vector3 omega = v.tail<3>(), v_lin = v.head<3>();
  Force h;
  h.head<3>() = m * (v_lin - c.cross(omega));
  h.tail<3>() = Ic * omega + c.cross(h.head<3>());
  bias.head<3>() = omega.cross(h.head<3>());  // v ×* h, spelled out so that it inlines here
  bias.tail<3>() = omega.cross(h.tail<3>()) + v_lin.cross(h.head<3>());
  if (!with_derivative_terms) return;
  Matrix3 Iw;  // Ī·[ω×], column j = Ī·(ω × e_j)
  Iw.col(0) = I_origin.col(1) * omega.z() - I_origin.col(2) * omega.y();
  Iw.col(1) = I_origin.col(2) * omega.x() - I_origin.col(0) * omega.z();
  Iw.col(2) = I_origin.col(0) * omega.y() - I_origin.col(1) * omega.x();
  // B's left columns are zero: Data builds them so and nothing writes them, so only the right
  // ones are written (and summed over subtrees in compositePass).
  B.topRightCorner<3, 3>() = 2.0 * skew(h.head<3>());
  Matrix3 br = m * symmetricSkewProduct(c, v_lin) + skew(h.tail<3>());
  br += Iw;
  br += Iw.transpose();
  B.bottomRightCorner<3, 3>() = br;
}

// out = m1 × m2 on raw [linear; angular] motions, one scalar at a time. The per-dof motions are
// built this way rather than with Eigen's 3-vector cross products, whose temporaries go through
// the stack in pieces and are read back whole: each such read waits for the stores to retire.
QUADMPC_INLINE void crossMotionScalars(const double* m1, const double* m2, double* out) {
  out[0] = m1[4] * m2[2] - m1[5] * m2[1] + m1[1] * m2[5] - m1[2] * m2[4];
  out[1] = m1[5] * m2[0] - m1[3] * m2[2] + m1[2] * m2[3] - m1[0] * m2[5];
  out[2] = m1[3] * m2[1] - m1[4] * m2[0] + m1[0] * m2[4] - m1[1] * m2[3];
  out[3] = m1[4] * m2[5] - m1[5] * m2[4];
  out[4] = m1[5] * m2[3] - m1[3] * m2[5];
  out[5] = m1[3] * m2[4] - m1[4] * m2[3];
}

}  // namespace

QUADMPC_SIMD_CLONES
void kinematicsPass(const Model& model, Data& data, const Eigen::Ref<const VectorX>& q,
                    const Eigen::Ref<const VectorX>& v, bool with_derivative_terms) {
  const int nb = model.nbodies();
  for (int i = 0; i < nb; ++i) {
    const Body& b = model.bodies[i];
    data.liMi[i] = jointPlacement(b, q);
    data.oMi[i] = b.parent < 0 ? data.liMi[i] : data.oMi[b.parent] * data.liMi[i];
    const Motion v_p = b.parent < 0 ? Motion::Zero() : data.ov[b.parent];
    if (b.nv == 6) {
      data.J.middleCols<6>(b.idx_v) = data.oMi[i].toActionMatrix();
    } else if (b.nv == 1) {
      data.J.col(b.idx_v) = data.oMi[i].actMotion(subspace(b));
    }
    Motion ov = v_p;
    for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) ov += data.J.col(k) * v[k];
    for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) {
      const double* Jk = data.J.col(k).data();
      double dJ[6], dW[6];
      crossMotionScalars(ov.data(), Jk, dJ);
      for (int r = 0; r < 6; ++r) data.dJ(r, k) = dJ[r];
      if (with_derivative_terms) {
        crossMotionScalars(Jk, v_p.data(), dW);
        for (int r = 0; r < 6; ++r) {
          data.dW(r, k) = dW[r];
          data.dC(r, k) = dJ[r] - dW[r];
        }
      }
    }
    data.ov[i] = ov;
    worldInertiaTerms(b.inertia, data.oMi[i], ov, with_derivative_terms, data.oY[i], data.obias[i],
                      data.oBcrb[i]);
    data.Ycrb[i] = data.oY[i];
  }
}

QUADMPC_SIMD_CLONES
void accelerationPass(const Model& model, Data& data, const Eigen::Ref<const VectorX>& v,
                      const Eigen::Ref<const VectorX>& a, const std::vector<Force>* fext,
                      bool with_derivative_terms, bool with_gravity) {
  const Motion g_world = with_gravity ? worldGravityOffset(model) : Motion::Zero();
  for (int i = 0; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    const Motion& a_p = b.parent < 0 ? g_world : data.oa_gf[b.parent];
    Motion oa = a_p;
    for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) {
      oa += data.J.col(k) * a[k] + data.dJ.col(k) * v[k];
      if (with_derivative_terms) {
        const Motion v_p = b.parent < 0 ? Motion::Zero() : data.ov[b.parent];
        double ja[6], wv[6];
        crossMotionScalars(data.J.col(k).data(), a_p.data(), ja);
        crossMotionScalars(data.dW.col(k).data(), v_p.data(), wv);
        for (int r = 0; r < 6; ++r) data.dU(r, k) = ja[r] - wv[r];
      }
    }
    data.oa_gf[i] = oa;
    data.of[i].noalias() = data.oY[i] * oa;
    data.of[i] += data.obias[i];
    // Most bodies carry no external wrench (a quadruped's feet do): skip the transform there.
    if (fext && !(*fext)[i].isZero(0.0)) data.of[i] -= data.oMi[i].actForce((*fext)[i]);
  }
}

QUADMPC_SIMD_CLONES
void compositePass(const Model& model, Data& data, bool with_derivative_terms,
                   bool accumulate_forces, const Eigen::Ref<const VectorX>& a) {
  for (int i = model.nbodies() - 1; i >= 0; --i) {
    const Body& b = model.bodies[i];
    for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) {
      const Motion Jk = data.J.col(k);
      data.P.col(k).noalias() = data.Ycrb[i] * Jk;
      if (with_derivative_terms) {
        // Bcrb's left columns are zero (worldInertiaTerms), so is the head of Bcrbᵀ·J_k.
        data.Q.col(k).head<3>().setZero();
        data.Q.col(k).tail<3>().noalias() = data.oBcrb[i].rightCols<3>().transpose() * Jk;
      }
      if (accumulate_forces) data.tau[k] = Jk.dot(data.of[i]) + model.armature[k] * a[k];
      // The path walk writes the ancestor entries of both triangles; entries between branches
      // are never written and stay at the zero Data was built with.
      const Force Pk = data.P.col(k);
      for (int j = k; j >= 0; j = model.dof_parent[j]) {
        data.M(j, k) = data.M(k, j) = data.J.col(j).dot(Pk);
      }
    }
    if (b.parent >= 0) {
      data.Ycrb[b.parent] += data.Ycrb[i];
      if (with_derivative_terms) {
        data.oBcrb[b.parent].rightCols<3>() += data.oBcrb[i].rightCols<3>();
      }
      if (accumulate_forces) data.of[b.parent] += data.of[i];
    }
  }
  data.M.diagonal() += model.armature;
}

// Needs, per body, the composites at the body's own subtree: compositePass leaves Ycrb and
// oBcrb of body i holding exactly its subtree sum, since accumulation only adds into parents.
QUADMPC_SIMD_CLONES
void derivativePass(const Model& model, Data& data, const Eigen::Ref<const VectorX>& a) {
  const int nv = model.nv;
  AlignedRowMatrix& D = data.dtau_dx;  // [∂τ/∂q | ∂τ/∂v]
  for (int i = model.nbodies() - 1; i >= 0; --i) {
    const Body& b = model.bodies[i];
    const Matrix6& Ycrb = data.Ycrb[i];
    const Matrix6& Bcrb = data.oBcrb[i];
    const Force& F = data.of[i];
    for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) {
      data.tau[k] = Motion(data.J.col(k)).dot(F) + model.armature[k] * a[k];
    }
    // Bcrb's left columns are zero (worldInertiaTerms): it reads only the angular part of a
    // motion, and Q = Bcrbᵀ·J only has an angular part.
    const auto Bang = Bcrb.rightCols<3>();
    for (int m = b.idx_v; m < b.idx_v + b.nv; ++m) {
      // In place, not copied: see the ancestor loop below.
      const auto Jm = data.J.col(m), w = data.dW.col(m), u = data.dU.col(m), c = data.dC.col(m);
      // Rows of this body's own dofs against column m (m ≼ k within the joint).
      for (int k = b.idx_v; k < b.idx_v + b.nv; ++k) {
        const auto Pk = data.P.col(k);
        const auto Qk = data.Q.col(k).tail<3>();
        D(k, m) = -Pk.dot(u) + Qk.dot(w.tail<3>());
        D(k, nv + m) = -Qk.dot(Jm.tail<3>()) + Pk.dot(c);
      }
      Force phi_q = crossForce(Jm, F);
      phi_q.noalias() -= Ycrb * u;
      phi_q.noalias() += Bang * w.tail<3>();
      Force phi_v;
      phi_v.noalias() = Ycrb * c;
      phi_v.noalias() -= Bang * Jm.tail<3>();
      const auto Pm = data.P.col(m);
      const auto Qm = data.Q.col(m).tail<3>();
      for (int j = model.dof_parent[b.idx_v]; j >= 0; j = model.dof_parent[j]) {
        // Read in place: a stack copy read back as its angular half straddles the copy's stores,
        // which defeats store forwarding.
        const auto Jj = data.J.col(j);
        // Row j, a strict ancestor, against column m.
        D(j, m) = Jj.dot(phi_q);
        D(j, nv + m) = Jj.dot(phi_v);
        // Row m against column j, with j's own motions.
        D(m, j) = -Pm.dot(data.dU.col(j)) + Qm.dot(data.dW.col(j).tail<3>());
        D(m, nv + j) = -Qm.dot(Jj.tail<3>()) + Pm.dot(data.dC.col(j));
      }
    }
    if (b.parent >= 0) data.of[b.parent] += F;
  }
}

}  // namespace quadmpc::dynamics::detail
