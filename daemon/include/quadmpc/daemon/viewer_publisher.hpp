#pragma once
// The I/O thread's publisher of what RViz2 shows (transport/dds viewer_writers.hpp):
// /robot_description (the URDF, once), /tf (odom → the root link from the estimator, and the root
// link → every other link from the measured joints) and the newest plan (as quadmpc_msgs/Plan,
// nav_msgs/Path and markers). Stamps are CLOCK_REALTIME, as ROS 2 nodes stamp, so that RViz2 and
// tf2 on other machines can use them.
#include <string>
#include <vector>

#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/plan_preview.hpp"
#include "quadmpc/daemon/telemetry_ring.hpp"
#include "quadmpc/dds/telemetry_writers.hpp"
#include "quadmpc/dds/viewer_writers.hpp"
#include "quadmpc/dynamics/data.hpp"
#include "quadmpc/dynamics/model.hpp"

namespace quadmpc::daemon {

class ViewerPublisher {
 public:
  // Reads the URDF of config.robot (allocates; not on a real-time thread).
  ViewerPublisher(const dds::Participant& participant, const DaemonConfig& config,
                  const dynamics::Model& model);

  void publishTransforms(const TelemetryRecord& latest);
  void publishPlan(const PlanPreview& plan);
  // The tf frame of the robot's root link (its URDF name), child of "odom".
  const std::string& baseFrame() const { return base_frame_; }

 private:
  const dynamics::Model& model_;
  dynamics::Data data_;
  std::string base_frame_;
  std::vector<int> feet_;         // frame ids of config.robot.feet
  std::vector<int> link_frames_;  // every link frame but the root's
  dds::RobotDescriptionWriter description_;
  dds::TransformWriter tf_;
  dds::PlanWriter plan_;
  dds::PlanViewWriter plan_view_;
  std::vector<dds::FrameTransform> transforms_;
  std::vector<dds::PlanKnot> knots_;
  Eigen::VectorXd q_;
};

// CLOCK_MONOTONIC nanoseconds as CLOCK_REALTIME nanoseconds, by the two clocks' offset now.
std::int64_t monotonicToRealtime(std::int64_t monotonic_ns);

}  // namespace quadmpc::daemon
