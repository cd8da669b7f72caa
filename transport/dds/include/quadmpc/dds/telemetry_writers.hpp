#pragma once
// Writers for the daemon's telemetry streams besides status: rt/joint_states, rt/odom and
// rt/quadmpc/plan, all best effort. Each keeps the storage its message borrows and reuses it
// from call to call. They run on the daemon's non-RT I/O thread, fed from its telemetry ring.
#include <quadmpc/dds/messages.hpp>
#include <quadmpc/dds/writer.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace quadmpc::dds {

class JointStateWriter {
 public:
  // `names` fixes the joint order of every message (ROS 2 convention: URDF joint names).
  JointStateWriter(const Participant& participant, std::vector<std::string> names);
  // q (rad), dq (rad/s) and tau (N m), each one value per joint name; a size mismatch is
  // refused (Failure with DDS_RETCODE_BAD_PARAMETER) rather than publishing a broken message.
  Status publish(std::int64_t stamp_ns, std::span<const double> q, std::span<const double> dq,
                 std::span<const double> tau);

 private:
  Topic<msg::JointState> topic_;
  Writer<msg::JointState> writer_;
  std::vector<std::string> names_;
  std::vector<char*> name_pointers_;
};

struct OdometryReport {
  std::int64_t stamp_ns = 0;
  std::array<double, 3> position{};  // m, in the odom frame
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> linear_velocity{};   // m/s, in the base frame
  std::array<double, 3> angular_velocity{};  // rad/s, in the base frame
};

class OdometryWriter {
 public:
  // frame_id: the fixed frame (ROS: "odom"); child_frame_id: the base (ROS: "base_link").
  OdometryWriter(const Participant& participant, std::string frame_id, std::string child_frame_id);
  Status publish(const OdometryReport& report);

 private:
  Topic<msg::Odometry> topic_;
  Writer<msg::Odometry> writer_;
  std::string frame_id_;
  std::string child_frame_id_;
};

struct PlanKnot {
  std::array<double, 3> base_position{};
  std::array<double, 4> base_orientation_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<std::array<double, 3>, 4> feet{};  // FL, FR, RL, RR
  std::uint8_t contact_mask = 0;                // bit i: foot i in contact
};

// Whether `foot` starts a stance at a knot with contacts `mask`, after a knot with `previous`
// (0 before knot 0): the plan's footholds, where a foot stands now or touches down later.
inline bool startsStance(std::uint8_t previous, std::uint8_t mask, int foot) noexcept {
  return ((mask >> foot) & 1u) != 0 && ((previous >> foot) & 1u) == 0;
}

class PlanWriter {
 public:
  PlanWriter(const Participant& participant, std::string frame_id);
  // stamp_ns: time of knot 0; dt: knot spacing in seconds.
  Status publish(std::int64_t stamp_ns, std::uint64_t solve_seq, double dt,
                 std::span<const PlanKnot> knots);

 private:
  Topic<msg::Plan> topic_;
  Writer<msg::Plan> writer_;
  std::string frame_id_;
  std::vector<msg::Pose> poses_;
  std::vector<msg::Point> feet_;
  std::vector<std::uint8_t> contacts_;
};

}  // namespace quadmpc::dds
