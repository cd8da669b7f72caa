#pragma once
// Per-joint kinematics shared by the algorithms (internal to dynamics/).
#include "quadmpc/dynamics/model.hpp"
#include "simd_clones.hpp"

namespace quadmpc::dynamics::detail {

// Motion subspace S of a 1-DoF joint in its body frame ([linear; angular]).
inline Motion subspace(const Body& b) {
  Motion s = Motion::Zero();
  if (b.joint_type == JointType::Revolute) {
    s.tail<3>() = b.axis;
  } else {
    s.head<3>() = b.axis;
  }
  return s;
}

// The body's placement in its parent (or in the world for the root) at configuration q. Always
// inlined: the world passes are built per SIMD target (simd_clones.hpp), and an out-of-line
// copy would run the baseline build in all of them.
QUADMPC_INLINE SE3 jointPlacement(const Body& b, const Eigen::Ref<const VectorX>& q) {
  switch (b.joint_type) {
    case JointType::FreeFlyer: {
      const Eigen::Quaterniond quat(q[b.idx_q + 6], q[b.idx_q + 3], q[b.idx_q + 4], q[b.idx_q + 5]);
      return {quat.normalized().toRotationMatrix(), q.segment<3>(b.idx_q)};
    }
    case JointType::Fixed:
      return b.placement;
    case JointType::Revolute:
      return {b.placement.R * axisRotation(b.axis, q[b.idx_q]), b.placement.p};
    case JointType::Prismatic:
      return {b.placement.R, b.placement.p + b.placement.R * (b.axis * q[b.idx_q])};
  }
  return b.placement;
}

// S·q̇ for the joint of body b, in its body frame.
inline Motion jointVelocity(const Body& b, const Eigen::Ref<const VectorX>& v) {
  if (b.nv == 6) return v.segment<6>(b.idx_v);
  if (b.nv == 0) return Motion::Zero();
  return subspace(b) * v[b.idx_v];
}

// The spatial acceleration of gravity as seen by the root body: -g expressed in its frame.
inline Motion rootGravityOffset(const Model& model, const SE3& oM0) {
  Motion g = Motion::Zero();
  g.head<3>() = oM0.R.transpose() * model.gravity;
  return -g;
}

}  // namespace quadmpc::dynamics::detail
