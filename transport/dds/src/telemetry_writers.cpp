#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/telemetry_writers.hpp>
#include <quadmpc/dds/topic_names.hpp>

#include <cstring>

namespace quadmpc::dds {

JointStateWriter::JointStateWriter(const Participant& participant, std::vector<std::string> names)
    : topic_(participant, topics::kJointStates),
      writer_(participant, topic_, Qos::telemetry()),
      names_(std::move(names)) {
  for (const std::string& name : names_) name_pointers_.push_back(borrow(name));
}

Status JointStateWriter::publish(std::int64_t stamp_ns, std::span<const double> q,
                                 std::span<const double> dq, std::span<const double> tau) {
  const std::size_t n = names_.size();
  if (q.size() != n || dq.size() != n || tau.size() != n) {
    return Failure{DDS_RETCODE_BAD_PARAMETER, "joint state: one value per joint expected"};
  }
  msg::JointState m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = to_time(stamp_ns);
  m.header.frame_id = borrow("");
  borrow(m.name, std::span(name_pointers_));
  borrow(m.position, q);
  borrow(m.velocity, dq);
  borrow(m.effort, tau);
  return writer_.write(m);
}

OdometryWriter::OdometryWriter(const Participant& participant, std::string frame_id,
                               std::string child_frame_id)
    : topic_(participant, topics::kOdometry),
      writer_(participant, topic_, Qos::telemetry()),
      frame_id_(std::move(frame_id)),
      child_frame_id_(std::move(child_frame_id)) {}

Status OdometryWriter::publish(const OdometryReport& r) {
  msg::Odometry m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = to_time(r.stamp_ns);
  m.header.frame_id = borrow(frame_id_);
  m.child_frame_id = borrow(child_frame_id_);
  m.pose.pose.position = to_point(r.position);
  m.pose.pose.orientation = to_quaternion(r.orientation_wxyz);
  m.twist.twist.linear = to_vector(r.linear_velocity);
  m.twist.twist.angular = to_vector(r.angular_velocity);
  // Covariances stay zero: the estimator does not report them (ROS reads all-zero as unknown).
  return writer_.write(m);
}

PlanWriter::PlanWriter(const Participant& participant, std::string frame_id)
    : topic_(participant, topics::kPlan),
      writer_(participant, topic_, Qos::telemetry()),
      frame_id_(std::move(frame_id)) {}

Status PlanWriter::publish(std::int64_t stamp_ns, std::uint64_t solve_seq, double dt,
                           std::span<const PlanKnot> knots) {
  poses_.resize(knots.size());
  feet_.resize(knots.size() * 4);
  contacts_.resize(knots.size());
  for (std::size_t k = 0; k < knots.size(); ++k) {
    poses_[k] = {to_point(knots[k].base_position), to_quaternion(knots[k].base_orientation_wxyz)};
    for (std::size_t foot = 0; foot < 4; ++foot)
      feet_[4 * k + foot] = to_point(knots[k].feet[foot]);
    contacts_[k] = knots[k].contact_mask;
  }
  msg::Plan m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = to_time(stamp_ns);
  m.header.frame_id = borrow(frame_id_);
  m.solve_seq = solve_seq;
  m.dt = dt;
  borrow(m.base_poses, std::span(poses_));
  borrow(m.foot_positions, std::span(feet_));
  borrow(m.contact_masks, std::span(contacts_));
  return writer_.write(m);
}

}  // namespace quadmpc::dds
