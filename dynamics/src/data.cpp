#include "quadmpc/dynamics/data.hpp"

#include <algorithm>

namespace quadmpc::dynamics {

Data::Data(const Model& model) {
  const std::size_t nb = model.bodies.size();
  const int nv = model.nv;
  const int nc = kMaxContactRows;
  liMi.assign(nb, SE3::Identity());
  oMi.assign(nb, SE3::Identity());
  v.assign(nb, Motion::Zero());
  a.assign(nb, Motion::Zero());
  a_gf.assign(nb, Motion::Zero());
  f.assign(nb, Force::Zero());
  oMf.assign(model.frames.size(), SE3::Identity());
  J = Matrix6X::Zero(6, nv);
  tau = VectorX::Zero(nv);
  nle = VectorX::Zero(nv);
  g = VectorX::Zero(nv);
  ddq = VectorX::Zero(nv);
  M = MatrixX::Zero(nv, nv);
  Minv = MatrixX::Zero(nv, nv);
  Mfactor = MatrixX::Zero(nv, nv);
  dof_subtree_end.resize(nv);
  for (int k = 0; k < nv; ++k) dof_subtree_end[k] = k + 1;
  for (int k = nv - 1; k >= 0; --k) {
    const int p = model.dof_parent[k];
    if (p >= 0) dof_subtree_end[p] = std::max(dof_subtree_end[p], dof_subtree_end[k]);
  }
  dof_run_start.resize(nv);
  for (int k = 0; k < nv; ++k) {
    const int p = model.dof_parent[k];
    dof_run_start[k] = p >= 0 && p == k - 1 ? dof_run_start[p] : k;
  }
  Ycrb.assign(nb, Matrix6::Zero());
  Ia.assign(nb, Matrix6::Zero());
  pa.assign(nb, Force::Zero());
  U.assign(nb, Vector6::Zero());
  Dinv = VectorX::Zero(nv);
  u = VectorX::Zero(nv);
  oY.assign(nb, Matrix6::Zero());
  obias.assign(nb, Force::Zero());
  ov.assign(nb, Motion::Zero());
  oa_gf.assign(nb, Motion::Zero());
  of.assign(nb, Force::Zero());
  oBcrb.assign(nb, Matrix6::Zero());
  dJ = Matrix6X::Zero(6, nv);
  P = Matrix6X::Zero(6, nv);
  Q = Matrix6X::Zero(6, nv);
  dW = Matrix6X::Zero(6, nv);
  dU = Matrix6X::Zero(6, nv);
  dC = Matrix6X::Zero(6, nv);
  dtau_dx = AlignedRowMatrix(nv, 2 * nv);
  ddq_dx = AlignedRowMatrix(nv, 2 * nv);
  ddq_dtau = AlignedRowMatrix(nv, nv);
  dlambda_dx = AlignedRowMatrix(nc, 2 * nv);
  dlambda_dtau = AlignedRowMatrix(nc, nv);
  dgamma_dx = AlignedRowMatrix(nc, 2 * nv);
  dpoint = AlignedRowMatrix(3, 2 * nv);
  force_turn = AlignedRowMatrix(nc, (nv + 3) / 4 * 4);  // zero padding to whole packs
  fext.assign(nb, Force::Zero());
  Jcom = Matrix3X::Zero(3, nv);
  subtree_mass.assign(nb, 0.0);
  subtree_com.assign(nb, Vector3::Zero());
  Jc = MatrixX::Zero(nc, nv);
  MinvJcT = AlignedRowMatrix(nv, nc);
  gamma = ContactVector::Zero(0);
  JMinvJt = ContactMatrix::Zero(0, 0);
  JMinvJt_chol = ContactMatrix::Zero(0, 0);
  lambda = ContactVector::Zero(0);
  a_free = VectorX::Zero(nv);
  tmp_nv = VectorX::Zero(nv);
}

void Data::restoreZeros() {
  std::fill(liMi.begin(), liMi.end(), SE3::Identity());
  std::fill(oMi.begin(), oMi.end(), SE3::Identity());
  std::fill(oMf.begin(), oMf.end(), SE3::Identity());
  for (auto* motions : {&v, &a, &a_gf, &ov, &oa_gf}) {
    std::fill(motions->begin(), motions->end(), Motion::Zero());
  }
  for (auto* forces : {&f, &pa, &obias, &of, &fext}) {
    std::fill(forces->begin(), forces->end(), Force::Zero());
  }
  for (auto* matrices : {&Ycrb, &Ia, &oY, &oBcrb}) {
    std::fill(matrices->begin(), matrices->end(), Matrix6::Zero());
  }
  std::fill(U.begin(), U.end(), Vector6::Zero());
  for (auto* m : {&J, &dJ, &P, &Q, &dW, &dU, &dC}) m->setZero();
  for (auto* x : {&tau, &nle, &g, &ddq, &Dinv, &u, &a_free, &tmp_nv}) x->setZero();
  for (auto* m : {&M, &Minv, &Mfactor, &Jc}) m->setZero();
  for (auto* m : {&dtau_dx, &ddq_dx, &ddq_dtau, &dlambda_dx, &dlambda_dtau, &dgamma_dx, &dpoint,
                  &force_turn, &MinvJcT}) {
    m->setZero();
  }
  Jcom.setZero();
  std::fill(subtree_mass.begin(), subtree_mass.end(), 0.0);
  std::fill(subtree_com.begin(), subtree_com.end(), Vector3::Zero());
  mass = 0.0;
  com.setZero();
  vcom.setZero();
  gamma.setZero();
  JMinvJt.setZero();
  JMinvJt_chol.setZero();
  lambda.setZero();
  contact_solve_ok = true;
  free_acceleration_solved = false;
}

}  // namespace quadmpc::dynamics
