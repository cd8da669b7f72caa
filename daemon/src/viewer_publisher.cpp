#include "quadmpc/daemon/viewer_publisher.hpp"

#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "quadmpc/dynamics/kinematics.hpp"

namespace quadmpc::daemon {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the URDF " + path + " for /robot_description");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::array<double, 4> wxyz(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.w(), q.x(), q.y(), q.z()};
}

std::int64_t nowNs(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

std::int64_t monotonicToRealtime(std::int64_t monotonic_ns) {
  return monotonic_ns + (nowNs(CLOCK_REALTIME) - nowNs(CLOCK_MONOTONIC));
}

ViewerPublisher::ViewerPublisher(const dds::Participant& participant, const DaemonConfig& config,
                                 const dynamics::Model& model)
    : model_(model),
      data_(model),
      base_frame_(model.bodies.front().name),
      description_(participant, readFile(config.robot.urdf_path)),
      tf_(participant),
      plan_(participant, "odom"),
      plan_view_(participant, "odom"),
      q_(Eigen::VectorXd::Zero(model.nq)) {
  for (const auto& foot : config.robot.feet) feet_.push_back(model.frameId(foot));
  transforms_.push_back({"odom", base_frame_, {}, {}});
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    const auto& frame = model.frames[f];
    const bool link =
        frame.type == dynamics::FrameType::Body || frame.type == dynamics::FrameType::Fixed;
    if (!link || frame.name == base_frame_) continue;
    link_frames_.push_back(f);
    transforms_.push_back({base_frame_, frame.name, {}, {}});
  }
}

void ViewerPublisher::publishTransforms(const TelemetryRecord& r) {
  // odom → base from the estimate.
  auto& base = transforms_.front();
  for (int i = 0; i < 3; ++i) base.translation[i] = r.base_position[i];
  base.rotation_wxyz = {r.base_orientation[3], r.base_orientation[0], r.base_orientation[1],
                        r.base_orientation[2]};
  // base → each link: kinematics with the base at the origin, so oMf is the link in the base.
  q_.setZero();
  q_[6] = 1.0;  // identity quaternion (x, y, z, w)
  const int j0 = model_.jointConfigurationOffset();
  for (int j = 0; j < model_.nj(); ++j) q_[j0 + j] = r.q[j];
  dynamics::forwardKinematics(model_, data_, q_);
  dynamics::updateFramePlacements(model_, data_);
  for (std::size_t i = 0; i < link_frames_.size(); ++i) {
    const auto& placement = data_.oMf[link_frames_[i]];
    auto& t = transforms_[i + 1];
    t.translation = {placement.p.x(), placement.p.y(), placement.p.z()};
    t.rotation_wxyz = wxyz(placement.R);
  }
  (void)tf_.publish(monotonicToRealtime(r.t_ns), transforms_);
}

void ViewerPublisher::publishPlan(const PlanPreview& plan) {
  knots_.resize(static_cast<std::size_t>(plan.n) + 1);
  for (int k = 0; k <= plan.n; ++k) {
    q_ = plan.q[k];
    dynamics::forwardKinematics(model_, data_, q_);
    dynamics::updateFramePlacements(model_, data_);
    dds::PlanKnot& knot = knots_[k];
    knot.base_position = {q_[0], q_[1], q_[2]};
    knot.base_orientation_wxyz = {q_[6], q_[3], q_[4], q_[5]};
    for (std::size_t foot = 0; foot < feet_.size() && foot < 4; ++foot) {
      const auto& p = data_.oMf[feet_[foot]].p;
      knot.feet[foot] = {p.x(), p.y(), p.z()};
    }
    knot.contact_mask = plan.contacts[k];
  }
  const std::int64_t stamp = monotonicToRealtime(plan.t0_ns);
  (void)plan_.publish(stamp, plan.seq, plan.dt, knots_);
  (void)plan_view_.publish(stamp, plan.dt, knots_);
}

}  // namespace quadmpc::daemon
