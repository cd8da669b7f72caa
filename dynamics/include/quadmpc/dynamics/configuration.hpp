#pragma once
// The configuration manifold: R^3 x SO(3) x R^nj for a floating base, treated as SE(3) x R^nj
// as Pinocchio does (the base moves along a constant body twist during integration).
#include <random>

#include <Eigen/Geometry>

#include "quadmpc/dynamics/model.hpp"

namespace quadmpc::dynamics {

// q ⊕ v: the configuration reached from q after moving with velocity v for unit time.
void integrate(const Model& model, const Eigen::Ref<const VectorX>& q,
               const Eigen::Ref<const VectorX>& v, Eigen::Ref<VectorX> q_out);
// q1 ⊖ q0: the velocity that takes q0 to q1 in unit time (the inverse of integrate).
void difference(const Model& model, const Eigen::Ref<const VectorX>& q0,
                const Eigen::Ref<const VectorX>& q1, Eigen::Ref<VectorX> v_out);

enum class Argument { First, Second };
// Jacobian (nv x nv) of integrate(q, v) with respect to q (First) or v (Second).
void dIntegrate(const Model& model, const Eigen::Ref<const VectorX>& q,
                const Eigen::Ref<const VectorX>& v, Eigen::Ref<MatrixX> J, Argument arg);
// The floating base's 6 x 6 blocks of both dIntegrate Jacobians, outside of which they are
// identity: what a caller that stores only the nontrivial part needs, without forming nv x nv.
// v: the velocity (its first six entries are read). Requires a floating base.
void dIntegrateBaseBlocks(const Eigen::Ref<const VectorX>& v, Eigen::Ref<MatrixX> first,
                          Eigen::Ref<MatrixX> second);
// The floating base's 6 x 6 block of dDifference (the rest is identity, negated for First).
// Requires a floating base.
void dDifferenceBaseBlock(const Eigen::Ref<const VectorX>& q0, const Eigen::Ref<const VectorX>& q1,
                          Eigen::Ref<MatrixX> block, Argument arg);
// Jacobian (nv x nv) of difference(q0, q1) with respect to q0 (First) or q1 (Second).
void dDifference(const Model& model, const Eigen::Ref<const VectorX>& q0,
                 const Eigen::Ref<const VectorX>& q1, Eigen::Ref<MatrixX> J, Argument arg);

// Base at the origin with identity orientation, joints at zero (clamped into their limits).
VectorX neutral(const Model& model);
// Makes the base quaternion unit length.
void normalize(const Model& model, Eigen::Ref<VectorX> q);
// A random configuration: base position in [-1, 1]^3, uniform orientation, joints uniform
// within their limits (within [-pi, pi] where a joint is unlimited).
VectorX randomConfiguration(const Model& model, std::mt19937& rng);
// The heading of an orientation: its rotation about the world z axis (Z-Y-X Euler yaw), in
// (-pi, pi]. For a free-flyer q, the quaternion is Eigen::Quaterniond(q[6], q[3], q[4], q[5]).
double yawOf(const Eigen::Quaterniond& orientation);

}  // namespace quadmpc::dynamics
