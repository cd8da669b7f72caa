#include "quadmpc/dynamics/configuration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadmpc/dynamics/lie_group.hpp"

namespace quadmpc::dynamics {
namespace {

SE3 basePose(const Eigen::Ref<const VectorX>& q) {
  const Eigen::Quaterniond quat(q[6], q[3], q[4], q[5]);  // stored x, y, z, w
  return {quat.normalized().toRotationMatrix(), q.head<3>()};
}

}  // namespace

void integrate(const Model& model, const Eigen::Ref<const VectorX>& q,
               const Eigen::Ref<const VectorX>& v, Eigen::Ref<VectorX> q_out) {
  const int nj = model.nj();
  const int oq = model.jointConfigurationOffset(), ov = model.jointVelocityOffset();
  if (model.floating()) {
    // Keep the quaternion's sign continuous with the input, so q_out stays near q.
    const SE3 M = basePose(q) * exp6(v.head<6>());
    Eigen::Quaterniond quat(M.R);
    quat.normalize();
    const Eigen::Quaterniond q_in(q[6], q[3], q[4], q[5]);
    if (quat.dot(q_in) < 0.0) quat.coeffs() = -quat.coeffs();
    q_out.head<3>() = M.p;
    q_out.segment<4>(3) = quat.coeffs();  // Eigen stores x, y, z, w
  }
  q_out.segment(oq, nj) = q.segment(oq, nj) + v.segment(ov, nj);
}

void difference(const Model& model, const Eigen::Ref<const VectorX>& q0,
                const Eigen::Ref<const VectorX>& q1, Eigen::Ref<VectorX> v_out) {
  const int nj = model.nj();
  const int oq = model.jointConfigurationOffset(), ov = model.jointVelocityOffset();
  if (model.floating()) v_out.head<6>() = log6(basePose(q0).inverse() * basePose(q1));
  v_out.segment(ov, nj) = q1.segment(oq, nj) - q0.segment(oq, nj);
}

namespace {

// M·exp(δ)·exp(ν) = M·exp(ν)·exp(Ad(exp(ν)⁻¹)·δ)
Matrix6 integrateBaseFirst(const Eigen::Ref<const VectorX>& v) {
  return exp6(v.head<6>()).inverse().toActionMatrix();
}

}  // namespace

void dIntegrate(const Model& model, const Eigen::Ref<const VectorX>& q,
                const Eigen::Ref<const VectorX>& v, Eigen::Ref<MatrixX> J, Argument arg) {
  (void)q;
  J.setIdentity();
  if (!model.floating()) return;
  if (arg == Argument::First) {
    J.topLeftCorner<6, 6>() = integrateBaseFirst(v);
  } else {
    J.topLeftCorner<6, 6>() = jexp6(v.head<6>());
  }
}

void dIntegrateBaseBlocks(const Eigen::Ref<const VectorX>& v, Eigen::Ref<MatrixX> first,
                          Eigen::Ref<MatrixX> second) {
  first.topLeftCorner<6, 6>() = integrateBaseFirst(v);
  second.topLeftCorner<6, 6>() = jexp6(v.head<6>());
}

void dDifferenceBaseBlock(const Eigen::Ref<const VectorX>& q0, const Eigen::Ref<const VectorX>& q1,
                          Eigen::Ref<MatrixX> block, Argument arg) {
  const SE3 M = basePose(q0).inverse() * basePose(q1);
  const Matrix6 Jlog = jlog6(log6(M));
  if (arg == Argument::Second) {
    block.topLeftCorner<6, 6>() = Jlog;
  } else {
    // log((M0·exp(δ))⁻¹·M1) = log(M·exp(-Ad(M⁻¹)·δ))
    block.topLeftCorner<6, 6>().noalias() = -Jlog * M.inverse().toActionMatrix();
  }
}

void dDifference(const Model& model, const Eigen::Ref<const VectorX>& q0,
                 const Eigen::Ref<const VectorX>& q1, Eigen::Ref<MatrixX> J, Argument arg) {
  J.setIdentity();
  if (arg == Argument::First) J.diagonal().setConstant(-1.0);
  if (model.floating()) dDifferenceBaseBlock(q0, q1, J, arg);
}

double yawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

VectorX neutral(const Model& model) {
  VectorX q = VectorX::Zero(model.nq);
  if (model.floating()) q[6] = 1.0;
  const int oq = model.jointConfigurationOffset();
  for (int j = 0; j < model.nj(); ++j) {
    q[oq + j] = std::clamp(0.0, model.lower_position_limit[j], model.upper_position_limit[j]);
  }
  return q;
}

void normalize(const Model& model, Eigen::Ref<VectorX> q) {
  if (!model.floating()) return;
  const double n = q.segment<4>(3).norm();
  if (n > 0.0) q.segment<4>(3) /= n;
}

VectorX randomConfiguration(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  VectorX q = neutral(model);
  if (model.floating()) {
    for (int i = 0; i < 3; ++i) q[i] = unit(rng);
    Eigen::Vector4d quat(gauss(rng), gauss(rng), gauss(rng), gauss(rng));  // uniform on S³
    q.segment<4>(3) = quat.normalized();
  }
  const int oq = model.jointConfigurationOffset();
  for (int j = 0; j < model.nj(); ++j) {
    double lo = model.lower_position_limit[j], hi = model.upper_position_limit[j];
    if (!std::isfinite(lo)) lo = -std::numbers::pi;
    if (!std::isfinite(hi)) hi = std::numbers::pi;
    std::uniform_real_distribution<double> in_limits(lo, hi);
    q[oq + j] = in_limits(rng);
  }
  return q;
}

}  // namespace quadmpc::dynamics
