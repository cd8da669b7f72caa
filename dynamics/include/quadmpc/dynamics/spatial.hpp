#pragma once
// Fixed-size spatial algebra (Featherstone, in Pinocchio's ordering).
//
// A motion (twist) is [linear; angular] and a force (wrench) is [force; moment], both as
// Eigen::Matrix<double, 6, 1>. The linear part first matches the free-flyer velocity layout of
// v, so base velocities and spatial velocities share one representation.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace quadmpc::dynamics {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Motion = Vector6;
using Force = Vector6;
using Matrix6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;
using MatrixX = Eigen::MatrixXd;
using VectorX = Eigen::VectorXd;

inline Matrix3 skew(const Vector3& v) {
  Matrix3 s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Rigid transform aMb: rotation R (columns are b's axes in a) and translation p (b's origin in
// a). It maps coordinates in b to coordinates in a.
struct SE3 {
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();

  static SE3 Identity() { return {}; }
  SE3 operator*(const SE3& b) const { return {R * b.R, p + R * b.p}; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  Vector3 act(const Vector3& point) const { return R * point + p; }

  // Motion in b expressed in a.
  Motion actMotion(const Motion& m) const {
    Motion out;
    out.tail<3>().noalias() = R * m.tail<3>();
    out.head<3>().noalias() = R * m.head<3>();
    out.head<3>() += p.cross(out.tail<3>());
    return out;
  }
  // Motion in a expressed in b.
  Motion actInvMotion(const Motion& m) const {
    Motion out;
    out.head<3>().noalias() = R.transpose() * (m.head<3>() - p.cross(m.tail<3>()));
    out.tail<3>().noalias() = R.transpose() * m.tail<3>();
    return out;
  }
  // Force in b expressed in a.
  Force actForce(const Force& f) const {
    Force out;
    out.head<3>().noalias() = R * f.head<3>();
    out.tail<3>().noalias() = R * f.tail<3>();
    out.tail<3>() += p.cross(out.head<3>());
    return out;
  }
  // Force in a expressed in b.
  Force actInvForce(const Force& f) const {
    Force out;
    out.head<3>().noalias() = R.transpose() * f.head<3>();
    out.tail<3>().noalias() = R.transpose() * (f.tail<3>() - p.cross(f.head<3>()));
    return out;
  }
  // The 6x6 matrix of actMotion (Featherstone's X, in [linear; angular] order).
  Matrix6 toActionMatrix() const {
    Matrix6 X;
    X.topLeftCorner<3, 3>() = R;
    X.topRightCorner<3, 3>().noalias() = skew(p) * R;
    X.bottomLeftCorner<3, 3>().setZero();
    X.bottomRightCorner<3, 3>() = R;
    return X;
  }
};

// m1 x m2: the derivative of motion m2 in a frame moving with m1.
inline Motion crossMotion(const Motion& m1, const Motion& m2) {
  Motion out;
  out.head<3>() = m1.tail<3>().cross(m2.head<3>()) + m1.head<3>().cross(m2.tail<3>());
  out.tail<3>() = m1.tail<3>().cross(m2.tail<3>());
  return out;
}

// m x* f: the derivative of force f in a frame moving with m.
inline Force crossForce(const Motion& m, const Force& f) {
  Force out;
  out.head<3>() = m.tail<3>().cross(f.head<3>());
  out.tail<3>() = m.tail<3>().cross(f.tail<3>()) + m.head<3>().cross(f.head<3>());
  return out;
}

// [m×]: the matrix of m1 ↦ m × m1 on motions.
inline Matrix6 motionCrossMatrix(const Motion& m) {
  Matrix6 X;
  X.topLeftCorner<3, 3>() = skew(m.tail<3>());
  X.topRightCorner<3, 3>() = skew(m.head<3>());
  X.bottomLeftCorner<3, 3>().setZero();
  X.bottomRightCorner<3, 3>() = X.topLeftCorner<3, 3>();
  return X;
}

// [m×*]: the matrix of f ↦ m ×* f on forces (= -[m×]ᵀ).
inline Matrix6 forceCrossMatrix(const Motion& m) {
  Matrix6 X;
  X.topLeftCorner<3, 3>() = skew(m.tail<3>());
  X.topRightCorner<3, 3>().setZero();
  X.bottomLeftCorner<3, 3>() = skew(m.head<3>());
  X.bottomRightCorner<3, 3>() = X.topLeftCorner<3, 3>();
  return X;
}

// [f×̄]: the matrix of m ↦ -(m ×* f), the force-cross product read as linear in the motion.
inline Matrix6 forceCrossBarMatrix(const Force& f) {
  Matrix6 X;
  X.topLeftCorner<3, 3>().setZero();
  X.topRightCorner<3, 3>() = skew(f.head<3>());
  X.bottomLeftCorner<3, 3>() = X.topRightCorner<3, 3>();
  X.bottomRightCorner<3, 3>() = skew(f.tail<3>());
  return X;
}

// Rigid-body inertia in a body's frame: mass, centre of mass c and rotational inertia about c.
struct Inertia {
  double mass = 0.0;
  Vector3 com = Vector3::Zero();
  Matrix3 inertia_com = Matrix3::Zero();

  // The momentum (force-like) of the body moving with motion m.
  Force operator*(const Motion& m) const {
    Force f;
    f.head<3>() = mass * (m.head<3>() - com.cross(m.tail<3>()));
    f.tail<3>() = inertia_com * m.tail<3>() + com.cross(f.head<3>());
    return f;
  }
  // Sum of two inertias expressed in the same frame (parallel-axis theorem about the new com).
  Inertia operator+(const Inertia& o) const {
    Inertia s;
    s.mass = mass + o.mass;
    if (s.mass <= 0.0) return s;
    s.com = (mass * com + o.mass * o.com) / s.mass;
    const Vector3 d1 = com - s.com, d2 = o.com - s.com;
    const Matrix3 k1 = skew(d1), k2 = skew(d2);
    s.inertia_com = inertia_com - mass * k1 * k1 + o.inertia_com - o.mass * k2 * k2;
    return s;
  }
  // This inertia (given in frame b) expressed in frame a, with M = aMb.
  Inertia transformed(const SE3& M) const {
    return {mass, M.act(com), M.R * inertia_com * M.R.transpose()};
  }
  // 6x6 spatial inertia matrix in [linear; angular] order.
  Matrix6 matrix() const {
    Matrix6 Y;
    const Matrix3 c = skew(com);
    Y.topLeftCorner<3, 3>() = mass * Matrix3::Identity();
    Y.topRightCorner<3, 3>() = -mass * c;
    Y.bottomLeftCorner<3, 3>() = mass * c;
    Y.bottomRightCorner<3, 3>() = inertia_com - mass * c * c;
    return Y;
  }
};

// Rotation about a unit axis by angle, without the Eigen::AngleAxis temporary dance: Rodrigues'
// c·I + s·[a×] + (1 - c)·a·aᵀ (for a unit axis [a×]² = a·aᵀ - I, which saves the 3x3 product).
inline Matrix3 axisRotation(const Vector3& axis, double angle) {
  const double s = std::sin(angle), c = std::cos(angle);
  Matrix3 r = (1.0 - c) * (axis * axis.transpose());
  r.diagonal().array() += c;
  const Vector3 sa = s * axis;
  r(0, 1) -= sa.z();
  r(0, 2) += sa.y();
  r(1, 0) += sa.z();
  r(1, 2) -= sa.x();
  r(2, 0) -= sa.y();
  r(2, 1) += sa.x();
  return r;
}

}  // namespace quadmpc::dynamics
