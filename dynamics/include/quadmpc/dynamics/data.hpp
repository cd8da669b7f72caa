#pragma once
// The workspace of the algorithms for one Model. Allocated once by the constructor; after that
// no algorithm allocates. Each thread owns its Data; the Model is shared read-only.
#include <vector>

#include <Eigen/Cholesky>

#include "quadmpc/dynamics/aligned_rows.hpp"
#include "quadmpc/dynamics/model.hpp"

namespace quadmpc::dynamics {

// Most 3D point contacts one contact-dynamics call may take (a quadruped needs 4; the margin
// covers robots with more feet or several points per foot).
inline constexpr int kMaxContacts = 8;
inline constexpr int kMaxContactRows = 3 * kMaxContacts;

// Contact-sized vectors and matrices with their storage inline: resizing them up to
// kMaxContactRows never allocates.
using ContactVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxContactRows, 1>;
using ContactMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxContactRows, kMaxContactRows>;

struct Data {
  explicit Data(const Model& model);

  // Kinematics, per body (local = body frame, o = world frame).
  std::vector<SE3> liMi;     // body in its parent
  std::vector<SE3> oMi;      // body in the world
  std::vector<Motion> v;     // spatial velocity, body frame
  std::vector<Motion> a;     // spatial acceleration, body frame
  std::vector<Motion> a_gf;  // spatial acceleration minus gravity, body frame (RNEA)
  std::vector<Force> f;      // RNEA body wrenches, body frame
  std::vector<SE3> oMf;      // per frame: placement in the world

  // Joint Jacobian in the world frame: column k is dof k's motion at the world origin.
  Matrix6X J;

  // Dynamics.
  VectorX tau;  // RNEA output
  VectorX nle;  // h(q, v) = C(q, v) v + g(q)
  VectorX g;    // generalized gravity
  VectorX ddq;  // ABA / contact dynamics output
  MatrixX M;    // joint-space inertia (full symmetric after crba)
  MatrixX Minv;

  // Featherstone's LTDL factor of M (M = Lᵀ D L): L unit lower triangular in the strict lower
  // triangle, D on the diagonal. Only ancestor entries are non-zero. The strict upper triangle
  // holds D·L transposed (Mfactor(i, k) = D_k·L(k, i) for i an ancestor of k), for the row
  // solves; other upper entries are stale.
  MatrixX Mfactor;
  // Per dof: one past its last descendant. Depth-first order makes every dof's descendants the
  // contiguous range after it, which the row solves walk for Lᵀ (from the model, fixed).
  std::vector<int> dof_subtree_end;
  // Per dof: the first dof of the run of consecutive dofs that ends at it on the walk to the
  // root (dof_parent[k] == k - 1 inside a run): the walk goes in contiguous row ranges.
  std::vector<int> dof_run_start;

  // CRBA: composite inertia of each subtree, in its body frame.
  std::vector<Matrix6> Ycrb;
  // ABA: articulated inertias, bias forces and the joint-space projections.
  std::vector<Matrix6> Ia;
  std::vector<Force> pa;
  std::vector<Vector6> U;  // Ia·S per 1-DoF joint
  VectorX Dinv;            // 1/(Sᵀ·Ia·S) per 1-DoF joint (indexed by v)
  VectorX u;               // τ - Sᵀ·pa per dof

  // Derivatives (world frame). Filled by computeRNEADerivatives and what builds on it.
  std::vector<Matrix6> oY;     // body inertia
  std::vector<Force> obias;    // v ×* (Y·v), the body velocity-product wrench
  std::vector<Motion> ov;      // spatial velocity
  std::vector<Motion> oa_gf;   // spatial acceleration minus gravity
  std::vector<Force> of;       // subtree sums of the body wrenches (minus external forces)
  std::vector<Matrix6> oBcrb;  // subtree sums of the bodies' Coriolis operators B(Y, v), whose
                               // left three columns are zero (as built; never written)
  Matrix6X dJ;                 // time derivative of J
  Matrix6X P;                  // per dof k: Ycrb·J_k (the composite momentum of its subtree)
  Matrix6X Q;                  // per dof k: Bcrbᵀ·J_k (zero linear part)
  Matrix6X dW, dU, dC;  // per dof m: J_m × v_p, J_m × a_p - (J_m × v_p) × v_p, J̇_m - J_m × v_p
  // Derivatives, row-major so that the branch-sparse solves update contiguous rows, with the
  // q and v parts side by side ([∂/∂q | ∂/∂v], nv + nv columns) so one solve serves both; on
  // cache lines (aligned_rows.hpp), as the solves' vector accesses want.
  AlignedRowMatrix dtau_dx;       // ∂RNEA/∂(q, v), nv x 2nv (∂q in the tangent space)
  AlignedRowMatrix ddq_dx;        // ∂ddq/∂(q, v), nv x 2nv
  AlignedRowMatrix ddq_dtau;      // ∂ddq/∂τ, nv x nv
  AlignedRowMatrix dlambda_dx;    // ∂λ/∂(q, v), kMaxContactRows x 2nv (top 3·nc rows used)
  AlignedRowMatrix dlambda_dtau;  // ∂λ/∂τ, kMaxContactRows x nv
  AlignedRowMatrix dgamma_dx;     // ∂(J·a + γ)/∂(q, v) at fixed a, kMaxContactRows x 2nv
  auto dtau_dq() { return dtau_dx.leftCols(tau.size()); }
  auto dtau_dv() { return dtau_dx.rightCols(tau.size()); }
  auto ddq_dq() { return ddq_dx.leftCols(tau.size()); }
  auto ddq_dv() { return ddq_dx.rightCols(tau.size()); }
  AlignedRowMatrix dpoint;  // scratch 3 x 2nv for point-velocity derivatives
  // Scratch kMaxContactRows x nv (padded to 4): λ_c × J_m,ang on the feet's paths.
  AlignedRowMatrix force_turn;
  std::vector<Force> fext;  // per body: the contact forces as body-frame wrenches

  // Centre of mass.
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Vector3 vcom = Vector3::Zero();
  Matrix3X Jcom;                     // 3 x nv
  std::vector<double> subtree_mass;  // per body
  std::vector<Vector3> subtree_com;  // per body, world frame

  // Contact dynamics, for up to kMaxContacts 3D contacts (nc of them in the last call).
  MatrixX Jc;                  // stacked contact Jacobians (kMaxContactRows x nv, top 3·nc used)
  AlignedRowMatrix MinvJcT;    // M⁻¹·Jcᵀ (nv x kMaxContactRows, left 3·nc used; the solve
                               // carries M⁻¹·(τ - h) in the next columns)
  ContactVector gamma;         // contact drift J̇·v plus the Baumgarte terms
  ContactMatrix JMinvJt;       // Jc·M⁻¹·Jcᵀ (+ damping)
  ContactMatrix JMinvJt_chol;  // its Cholesky factor L (lower triangle): J·M⁻¹·Jᵀ = L·Lᵀ
  ContactVector lambda;        // contact forces (or impulses) on the robot, 3 per contact
  bool contact_solve_ok = true;           // false when J·M⁻¹·Jᵀ was singular (add damping)
  VectorX a_free;                         // M⁻¹·(τ - h)
  bool free_acceleration_solved = false;  // a_free came with the contact system's preparation
  VectorX tmp_nv;                         // scratch of size nv

  // NaN or Inf in a call's arguments or results. The branch-sparse passes write the entries on
  // the kinematic paths only and rely on the rest staying at the zeros Data was built with; a
  // non-finite number spreads over whole rows (0·NaN is NaN) into entries that no later call
  // overwrites, so one bad call would make every later result NaN. The algorithms that write
  // such matrices therefore set this flag after a non-finite call, and the next call begins
  // with restoreZeros().
  bool tainted = false;
  // Every quantity back to the value the constructor gave it, sizes kept (no allocation).
  void restoreZeros();
};

}  // namespace quadmpc::dynamics
