#include "quadmpc/solver/multibody/residual_contact.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace quadmpc::solver {
namespace {

MultibodySharedData& sharedOf(ResidualData& data) {
  return static_cast<MultibodySharedData&>(*data.shared);
}

void checkFrame(const dynamics::Model& model, int frame, const char* who) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size())) {
    throw std::invalid_argument(std::string(who) + ": frame id out of range");
  }
}

}  // namespace

ResidualContactForce::ResidualContactForce(std::shared_ptr<const StateMultibody> state, int frame,
                                           const Eigen::Vector3d& reference, int nu)
    : ResidualModelMultibody(state, 3, nu), frame_(frame), reference_(reference) {
  checkFrame(robot(), frame, "ResidualContactForce");
}

void ResidualContactForce::calc(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  const auto& shared = sharedOf(data);
  const int c = contactIndex(shared, frame_);
  if (c < 0) {
    data.r.setZero();
    return;
  }
  data.r = shared.pin->lambda.segment<3>(3 * c) - reference_;
}

void ResidualContactForce::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  calc(data, x, u);
  const auto& shared = sharedOf(data);
  const int c = contactIndex(shared, frame_);
  if (c < 0) {
    data.Rx.setZero();
    data.Ru.setZero();
    return;
  }
  const int nv = robot().nv;
  data.Rx = shared.pin->dlambda_dx.middleRows(3 * c, 3);
  data.Ru = shared.pin->dlambda_dtau.block(3 * c, nv - shared.nu, 3, shared.nu);
}

ResidualContactFrictionCone::ResidualContactFrictionCone(
    std::shared_ptr<const StateMultibody> state, int frame, double mu, int facets, int nu)
    : ResidualModelMultibody(state, facets + 1, nu),
      frame_(frame),
      facets_(facets),
      A_(Eigen::MatrixXd::Zero(facets + 1, 3)) {
  checkFrame(robot(), frame, "ResidualContactFrictionCone");
  if (facets < 3) throw std::invalid_argument("ResidualContactFrictionCone: facets must be >= 3");
  setFriction(mu);
}

void ResidualContactFrictionCone::setFriction(double mu) {
  if (!(mu > 0.0)) throw std::invalid_argument("ResidualContactFrictionCone: mu must be > 0");
  const double inner = mu * std::cos(std::numbers::pi / facets_);
  for (int i = 0; i < facets_; ++i) {
    const double theta = 2.0 * std::numbers::pi * i / facets_;
    A_(i, 0) = std::cos(theta);
    A_(i, 1) = std::sin(theta);
    A_(i, 2) = -inner;
  }
  A_.row(facets_) << 0.0, 0.0, -1.0;
}

Eigen::VectorXd ResidualContactFrictionCone::lowerBound() const {
  return Eigen::VectorXd::Constant(nr(), -std::numeric_limits<double>::infinity());
}

Eigen::VectorXd ResidualContactFrictionCone::upperBound() const {
  return Eigen::VectorXd::Zero(nr());
}

void ResidualContactFrictionCone::calc(ResidualData& data, ConstVectorRef, ConstVectorRef) const {
  const auto& shared = sharedOf(data);
  const int c = contactIndex(shared, frame_);
  if (c < 0) {
    data.r.setZero();
    return;
  }
  data.r.noalias() = A_ * shared.pin->lambda.segment<3>(3 * c);
}

void ResidualContactFrictionCone::calcDiff(ResidualData& data, ConstVectorRef x,
                                           ConstVectorRef u) const {
  calc(data, x, u);
  const auto& shared = sharedOf(data);
  const int c = contactIndex(shared, frame_);
  if (c < 0) {
    data.Rx.setZero();
    data.Ru.setZero();
    return;
  }
  const int nv = robot().nv;
  data.Rx.noalias() = A_ * shared.pin->dlambda_dx.middleRows(3 * c, 3);
  data.Ru.noalias() = A_ * shared.pin->dlambda_dtau.block(3 * c, nv - shared.nu, 3, shared.nu);
}

}  // namespace quadmpc::solver
