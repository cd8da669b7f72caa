#include "quadmpc/sim/sim_dds.hpp"

#include <time.h>

#include <algorithm>
#include <cstring>
#include <span>

#include "quadmpc/dds/conversions.hpp"
#include "quadmpc/dds/telemetry_writers.hpp"
#include "quadmpc/dds/topic_names.hpp"

namespace quadmpc::sim {
namespace {

dds::msg::Vector3 to_vector(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
dds::msg::Quaternion to_quaternion(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
void diagonal(double (&covariance)[9], double sigma) {
  std::memset(covariance, 0, sizeof covariance);
  covariance[0] = covariance[4] = covariance[8] = sigma * sigma;
}
// Commands are stamped with the system clock, as ROS 2 nodes (and quadmpc-ctl) do.
dds::msg::Time now_stamp() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return dds::to_time(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec);
}

}  // namespace

ImuPublisher::ImuPublisher(const dds::Participant& participant, std::string frame_id)
    : topic_(participant, dds::topics::kImu),
      writer_(participant, topic_, dds::Qos::telemetry()),
      frame_id_(std::move(frame_id)) {}

dds::Status ImuPublisher::publish(std::int64_t stamp_ns, const ImuReading& r,
                                  const ImuSettings& noise) {
  dds::msg::Imu m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = dds::to_time(stamp_ns);
  m.header.frame_id = dds::borrow(frame_id_);
  m.orientation = to_quaternion(r.orientation);
  diagonal(m.orientation_covariance, noise.orientation_noise);
  m.angular_velocity = to_vector(r.angular_velocity);
  diagonal(m.angular_velocity_covariance, noise.gyro_noise);
  m.linear_acceleration = to_vector(r.linear_acceleration);
  diagonal(m.linear_acceleration_covariance, noise.accel_noise);
  return writer_.write(m);
}

GroundTruthPublisher::GroundTruthPublisher(const dds::Participant& participant,
                                           std::string child_frame_id,
                                           std::vector<std::string> feet)
    : topic_(participant, kGroundTruthTopic),
      writer_(participant, topic_, dds::Qos::telemetry()),
      child_frame_id_(std::move(child_frame_id)),
      feet_(std::move(feet)),
      forces_(feet_.size()) {
  for (const std::string& foot : feet_) foot_pointers_.push_back(dds::borrow(foot));
}

dds::Status GroundTruthPublisher::publish(std::int64_t stamp_ns, const GroundTruth& g) {
  dds::msg::GroundTruth m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = dds::to_time(stamp_ns);
  m.header.frame_id = dds::borrow(frame_id_);
  m.child_frame_id = dds::borrow(child_frame_id_);
  m.pose.position = {g.position.x(), g.position.y(), g.position.z()};
  m.pose.orientation = to_quaternion(g.orientation);
  m.linear_velocity = to_vector(g.linear_velocity);
  m.angular_velocity = to_vector(g.angular_velocity);
  const std::size_t feet = std::min(forces_.size(), g.foot_forces.size());
  for (std::size_t f = 0; f < feet; ++f) forces_[f] = to_vector(g.foot_forces[f]);
  dds::borrow(m.foot_names, std::span<char* const>(foot_pointers_.data(), feet));
  dds::borrow(m.foot_forces, std::span<const dds::msg::Vector3>(forces_.data(), feet));
  return writer_.write(m);
}

DdsCommandSink::DdsCommandSink(const dds::Participant& participant)
    : gait_topic_(participant, dds::topics::kGaitCommand),
      gait_writer_(participant, gait_topic_, dds::Qos::command()),
      twist_topic_(participant, dds::topics::kCmdVel),
      twist_writer_(participant, twist_topic_, dds::Qos::command()),
      estop_topic_(participant, dds::topics::kEStop),
      estop_writer_(participant, estop_topic_, dds::Qos::command()) {}

void DdsCommandSink::gait_command(const dds::GaitParameters& gait, const dds::Velocity& velocity) {
  dds::msg::GaitCommand m = dds::to_gait_command(gait, velocity);
  m.header.stamp = now_stamp();
  m.header.frame_id = dds::borrow("");
  (void)gait_writer_.write(m);
}

void DdsCommandSink::cmd_vel(const dds::Velocity& velocity) {
  const dds::msg::Twist m = dds::to_twist(velocity);
  (void)twist_writer_.write(m);
}

void DdsCommandSink::estop(bool engage, const std::string& reason) {
  dds::msg::EStop m;
  std::memset(&m, 0, sizeof m);
  m.header.stamp = now_stamp();
  m.header.frame_id = dds::borrow("");
  m.engage = engage;
  m.reason = dds::borrow(reason);
  (void)estop_writer_.write(m);
}

ControllerStatusListener::ControllerStatusListener(const dds::Participant& participant)
    : topic_(participant, dds::topics::kStatus),
      reader_(participant, topic_, dds::Qos::telemetry()),
      plan_topic_(participant, dds::topics::kPlan),
      plan_reader_(participant, plan_topic_, dds::Qos::telemetry()) {}

void ControllerStatusListener::takePlan(std::int64_t now_ns) {
  bool fresh = false;
  while (true) {
    const auto taken = plan_reader_.take(plan_sample_);
    if (!taken.ok() || !taken.value()) break;
    fresh = true;
  }
  if (!fresh) {
    if (now_ns - plan_heard_ns_ > 1'000'000'000) {
      report_.plan_base.clear();
      report_.plan_footholds.clear();
    }
    return;
  }
  plan_heard_ns_ = now_ns;
  const dds::msg::Plan& plan = plan_sample_.get();
  const auto poses = dds::view(plan.base_poses);
  const auto feet = dds::view(plan.foot_positions);
  const auto contacts = dds::view(plan.contact_masks);
  report_.plan_base.clear();
  report_.plan_footholds.clear();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto& p = poses[k].position;
    report_.plan_base.emplace_back(p.x, p.y, p.z);
    if (contacts.size() != poses.size() || feet.size() != 4 * poses.size()) continue;
    for (std::size_t foot = 0; foot < 4; ++foot) {
      const auto& f = feet[4 * k + foot];
      if (dds::startsStance(k > 0 ? contacts[k - 1] : 0, contacts[k], static_cast<int>(foot)))
        report_.plan_footholds.emplace_back(f.x, f.y, f.z);
    }
  }
}

const ControllerReport& ControllerStatusListener::poll() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::int64_t now_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
  bool fresh = false;
  while (true) {
    const auto taken = reader_.take(sample_);
    if (!taken.ok() || !taken.value()) break;
    fresh = true;
  }
  if (fresh) {
    const dds::msg::Status& s = sample_.get();
    heard_ns_ = now_ns;
    report_.mode = s.mode < dds::kModeCount ? dds::to_string(static_cast<dds::Mode>(s.mode))
                                            : (s.mode == 6 ? "fault" : "?");
    const dds::msg::Twist& v = s.active_command.velocity;
    report_.command = Eigen::Vector3d(v.linear.x, v.linear.y, v.angular.z);
    report_.solver_rate_hz = s.solver_rate;
  } else if (now_ns - heard_ns_ > 1'000'000'000) {
    report_.mode.clear();
    report_.command.reset();
    report_.solver_rate_hz.reset();
  }
  takePlan(now_ns);
  return report_;
}

}  // namespace quadmpc::sim
