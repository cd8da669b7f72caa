#include "quadmpc/solver/multibody/residual_kinematics.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/cost.hpp"

namespace quadmpc::solver {
namespace {

using dynamics::Motion;
using dynamics::Vector3;

const StateMultibody& checkedState(const std::shared_ptr<const StateMultibody>& state) {
  if (!state) throw std::invalid_argument("multibody residual: null state");
  return *state;
}

void checkFrame(const dynamics::Model& model, int frame, const char* who) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    throw std::invalid_argument(std::string(who) + ": frame id out of range");
  }
}

MultibodySharedData& sharedOf(ResidualData& data) {
  return static_cast<MultibodySharedData&>(*data.shared);
}

// The workspace the knot's dynamics filled in this call.
dynamics::Data& workspaceOf(ResidualData& data) {
  return *sharedOf(data).pin;
}

// Motion cross product [v; ω] × [v2; ω2] = [ω × v2 + v × ω2; ω × ω2].
Motion cross(const Motion& a, const Motion& b) {
  Motion out;
  out.head<3>() = a.tail<3>().cross(b.head<3>()) + a.head<3>().cross(b.tail<3>());
  out.tail<3>() = a.tail<3>().cross(b.tail<3>());
  return out;
}

// Lx = Rqᵀ·Ar and Lqq = Rqᵀ·diag(Arr)·Rq on the dofs' entries, rows and columns, for nr = 3:
// one 3-term dot product an entry, each entry below the diagonal mirrored above it. At 9 to 18
// dofs this is a fraction of what a general product (or an Eigen expression of run-time size,
// or vector loops over the dofs, both tried) spends in set-up.
void gaussNewtonOnDofs(const ResidualData& R, const ActivationData& A, CostData& c,
                       std::span<const int> dofs) {
  using ConstColumnMap = Eigen::Map<const Eigen::Vector3d>;
  // Column j of the 3 × ndx Rx starts at Rq + 3·j (ArrRx has the same layout).
  const double* Rq = R.Rx.data();
  double* ArrRq = c.ArrRx.data();
  const ConstColumnMap Ar(A.Ar.data()), Arr(A.Arr.data());
  for (const int j : dofs) {
    const ConstColumnMap Rj(Rq + 3 * j);
    Eigen::Map<Eigen::Vector3d>(ArrRq + 3 * j) = Arr.cwiseProduct(Rj);
    c.Lx[j] = Rj.dot(Ar);
  }
  const Eigen::Index ld = c.Lxx.outerStride();
  double* L = c.Lxx.data();
  const std::size_t n = dofs.size();
  for (std::size_t b = 0; b < n; ++b) {
    const Eigen::Index j = dofs[b];
    const ConstColumnMap ArrRj(ArrRq + 3 * j);
    double* column_j = L + j * ld;
    double* row_j = L + j;
    for (std::size_t a = b; a < n; ++a) {
      const Eigen::Index i = dofs[a];
      const double v = ConstColumnMap(Rq + 3 * i).dot(ArrRj);
      column_j[i] = v;
      row_j[i * ld] = v;
    }
  }
}

}  // namespace

ResidualModelMultibody::ResidualModelMultibody(std::shared_ptr<const StateMultibody> state, int nr,
                                               int nu)
    : ResidualModelAbstract(state, nr, nu),
      model_(checkedState(state).modelPtr()),
      all_dofs_(static_cast<std::size_t>(model_->nv)) {
  std::iota(all_dofs_.begin(), all_dofs_.end(), 0);
}

std::unique_ptr<ResidualData> ResidualModelMultibody::createData(
    DataCollectorAbstract* shared) const {
  multibodyShared(shared, "multibody residual");
  return ResidualModelAbstract::createData(shared);
}

void ResidualModelMultibody::configurationGaussNewton(const ResidualData& R,
                                                      const ActivationData& A, CostData& c,
                                                      std::span<const int> dofs) const {
  // Outside the dofs' rows and columns the derivatives keep their initial zeros (within
  // configurationSupport).
  if (nr() == 3) {
    gaussNewtonOnDofs(R, A, c, dofs);
  } else {
    ResidualModelAbstract::gaussNewton(R, A, c);  // dense, for rows counts not seen yet
  }
}

DerivativeSupport ResidualModelMultibody::configurationSupport() const {
  DerivativeSupport s;
  s.x_block = model_->nv;
  return s;
}

ResidualFrameTranslation::ResidualFrameTranslation(std::shared_ptr<const StateMultibody> state,
                                                   int frame, const Eigen::Vector3d& reference,
                                                   int nu)
    : ResidualModelMultibody(state, 3, nu), frame_(frame), reference_(reference) {
  checkFrame(robot(), frame, "ResidualFrameTranslation");
  const auto& model = robot();
  for (int k = model.lastDofOnPath(model.frames[frame_].body); k >= 0; k = model.dof_parent[k]) {
    path_dofs_.push_back(k);
  }
  std::reverse(path_dofs_.begin(), path_dofs_.end());
}

void ResidualFrameTranslation::calc(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  auto& pin = workspaceOf(data);
  data.r = dynamics::updateFramePlacement(robot(), pin, frame_).p - reference_;
}

void ResidualFrameTranslation::calcDiff(ResidualData& data, ConstVectorRef x,
                                        ConstVectorRef u) const {
  calc(data, x, u);
  const auto& pin = workspaceOf(data);
  const Vector3& p = pin.oMf[frame_].p;
  // Only the dofs on the frame's path to the root move it: the other columns are never written
  // and keep the zeros the data was created with.
  for (const int k : path_dofs_) {
    const Motion Jk = pin.J.col(k);
    data.Rx.col(k) = Jk.head<3>() + Jk.tail<3>().cross(p);
  }
}

ResidualFrameVelocity::ResidualFrameVelocity(std::shared_ptr<const StateMultibody> state, int frame,
                                             const Eigen::Matrix<double, 6, 1>& reference, int nu)
    : ResidualModelMultibody(state, 6, nu), frame_(frame), reference_(reference) {
  checkFrame(robot(), frame, "ResidualFrameVelocity");
}

void ResidualFrameVelocity::calc(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  auto& pin = workspaceOf(data);
  const Vector3& p = dynamics::updateFramePlacement(robot(), pin, frame_).p;
  const Motion& ov = pin.ov[robot().frames[frame_].body];
  data.r.head<3>() = ov.head<3>() + ov.tail<3>().cross(p) - reference_.head<3>();
  data.r.tail<3>() = ov.tail<3>() - reference_.tail<3>();
}

// With ov the body's world velocity (at the world origin) and p the frame origin:
// v_p = ov_lin + ω × p. Turning dof m rotates every joint column after it about J_m, so
// ∂ov/∂q_m = J_m × (ov − ov_before_m), where ov_before_m is the velocity of the body the joint
// of m hangs from (zero for the floating base), and ∂p/∂q_m = J_m's velocity at p.
void ResidualFrameVelocity::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
  const auto& model = robot();
  const auto& pin = workspaceOf(data);
  const int nv = model.nv;
  const int body = model.frames[frame_].body;
  const Vector3& p = pin.oMf[frame_].p;
  const Motion& ov = pin.ov[body];
  const Vector3 omega = ov.tail<3>();
  data.Rx.setZero();
  for (int m = model.lastDofOnPath(body); m >= 0; m = model.dof_parent[m]) {
    const Motion Jm = pin.J.col(m);
    const int parent = model.bodies[model.dof_body[m]].parent;
    const Motion ov_before = parent < 0 ? Motion::Zero() : pin.ov[parent];
    const Motion dov = cross(Jm, ov - ov_before);
    const Vector3 dp = Jm.head<3>() + Jm.tail<3>().cross(p);
    data.Rx.block<3, 1>(0, m) = dov.head<3>() + dov.tail<3>().cross(p) + omega.cross(dp);
    data.Rx.block<3, 1>(3, m) = dov.tail<3>();
    data.Rx.block<3, 1>(0, nv + m) = dp;
    data.Rx.block<3, 1>(3, nv + m) = Jm.tail<3>();
  }
}

ResidualCoMPosition::ResidualCoMPosition(std::shared_ptr<const StateMultibody> state,
                                         const Eigen::Vector3d& reference, int nu)
    : ResidualModelMultibody(state, 3, nu), reference_(reference) {}

void ResidualCoMPosition::calc(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  auto& pin = workspaceOf(data);
  centerOfMassFromKinematics(robot(), pin, false);
  data.r = pin.com - reference_;
}

void ResidualCoMPosition::calcDiff(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  auto& pin = workspaceOf(data);
  centerOfMassFromKinematics(robot(), pin, true);
  data.r = pin.com - reference_;
  data.Rx.leftCols(robot().nv) = pin.Jcom;
}

ResidualBaseVelocity::ResidualBaseVelocity(std::shared_ptr<const StateMultibody> state,
                                           const Eigen::Matrix<double, 6, 1>& reference, int nu)
    : ResidualModelMultibody(state, 6, nu), reference_(reference) {
  if (!robot().floating()) throw std::invalid_argument("ResidualBaseVelocity: no floating base");
}

void ResidualBaseVelocity::calc(ResidualData& data, ConstVectorRef x, ConstVectorRef) const {
  data.r = x.segment<6>(state().nq()) - reference_;
}

std::unique_ptr<ResidualData> ResidualBaseVelocity::createData(
    DataCollectorAbstract* shared) const {
  auto data = ResidualModelMultibody::createData(shared);
  data->Rx.block<6, 6>(0, state().nv()).setIdentity();  // constant: calcDiff leaves it
  return data;
}

void ResidualBaseVelocity::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
}

ResidualJointPosition::ResidualJointPosition(std::shared_ptr<const StateMultibody> state, int nu)
    : ResidualModelMultibody(state, checkedState(state).model().nj(), nu) {}

void ResidualJointPosition::calc(ResidualData& data, ConstVectorRef x, ConstVectorRef) const {
  data.r = x.segment(robot().jointConfigurationOffset(), nr());
}

std::unique_ptr<ResidualData> ResidualJointPosition::createData(
    DataCollectorAbstract* shared) const {
  auto data = ResidualModelMultibody::createData(shared);
  // Constant: calcDiff leaves it.
  data->Rx.block(0, robot().jointVelocityOffset(), nr(), nr()).setIdentity();
  return data;
}

void ResidualJointPosition::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
}

ResidualJointVelocity::ResidualJointVelocity(std::shared_ptr<const StateMultibody> state, int nu)
    : ResidualModelMultibody(state, checkedState(state).model().nj(), nu) {}

void ResidualJointVelocity::calc(ResidualData& data, ConstVectorRef x, ConstVectorRef) const {
  data.r = x.segment(robot().nq + robot().jointVelocityOffset(), nr());
}

std::unique_ptr<ResidualData> ResidualJointVelocity::createData(
    DataCollectorAbstract* shared) const {
  auto data = ResidualModelMultibody::createData(shared);
  // The velocity half of the tangent space, constant: calcDiff leaves it.
  data->Rx.block(0, robot().nv + robot().jointVelocityOffset(), nr(), nr()).setIdentity();
  return data;
}

void ResidualJointVelocity::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
}

void centerOfMassFromKinematics(const dynamics::Model& model, dynamics::Data& pin, bool jacobian) {
  const int nb = model.nbodies();
  for (int i = 0; i < nb; ++i) {
    const auto& Y = model.bodies[i].inertia;
    pin.subtree_mass[i] = Y.mass;
    pin.subtree_com[i] = Y.mass * pin.oMi[i].act(Y.com);
  }
  for (int i = nb - 1; i > 0; --i) {
    const int p = model.bodies[i].parent;
    pin.subtree_mass[p] += pin.subtree_mass[i];
    pin.subtree_com[p] += pin.subtree_com[i];
  }
  for (int i = 0; i < nb; ++i) {
    if (pin.subtree_mass[i] > 0.0) pin.subtree_com[i] /= pin.subtree_mass[i];
  }
  pin.mass = pin.subtree_mass[0];
  pin.com = pin.subtree_com[0];
  if (!jacobian) return;
  // A dof carries its subtree rigidly: the subtree's centre of mass moves with the dof's twist,
  // weighted by the subtree's share of the mass.
  for (int k = 0; k < model.nv; ++k) {
    const int i = model.dof_body[k];
    const Motion col = pin.J.col(k);
    pin.Jcom.col(k) = (pin.subtree_mass[i] / pin.mass) *
                      (col.head<3>() + col.tail<3>().cross(pin.subtree_com[i]));
  }
}

}  // namespace quadmpc::solver
