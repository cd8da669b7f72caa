#pragma once
// What RViz2 needs to show the robot and its plan, with ROS 2's types and names:
// /robot_description (the URDF, latched), /tf (every link's transform) and the newest plan as a
// nav_msgs/Path (/quadmpc/plan/path) and as markers (/quadmpc/plan/markers: footholds, swing
// paths, the base path). Stamps are the caller's; the daemon gives them in CLOCK_REALTIME, as
// ROS 2 nodes stamp. Each writer keeps the storage its messages borrow and reuses it.
#include <quadmpc/dds/messages.hpp>
#include <quadmpc/dds/telemetry_writers.hpp>
#include <quadmpc/dds/writer.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace quadmpc::dds {

class RobotDescriptionWriter {
 public:
  // Publishes `urdf` once; transient local durability hands it to readers that come later.
  RobotDescriptionWriter(const Participant& participant, std::string urdf);

 private:
  Topic<msg::String> topic_;
  Writer<msg::String> writer_;
  std::string urdf_;
};

struct FrameTransform {
  std::string parent, child;  // tf frame ids (URDF link names, "odom")
  std::array<double, 3> translation{};
  std::array<double, 4> rotation_wxyz{1.0, 0.0, 0.0, 0.0};
};

class TransformWriter {
 public:
  explicit TransformWriter(const Participant& participant);
  Status publish(std::int64_t stamp_ns, std::span<const FrameTransform> transforms);

 private:
  Topic<msg::TFMessage> topic_;
  Writer<msg::TFMessage> writer_;
  std::vector<msg::TransformStamped> stamped_;
};

class PlanViewWriter {
 public:
  // frame_id: the frame the plan's positions are in ("odom").
  PlanViewWriter(const Participant& participant, std::string frame_id);
  // stamp_ns: the time of knot 0; dt: the knot spacing. Writes the path and the markers.
  Status publish(std::int64_t stamp_ns, double dt, std::span<const PlanKnot> knots);

  // The marker ids and namespaces, for viewers that filter them.
  static constexpr const char* kBasePath = "base_path";   // LINE_STRIP of the base
  static constexpr const char* kSwing = "feet";           // a LINE_STRIP per foot (id 0..3)
  static constexpr const char* kFootholds = "footholds";  // SPHERE_LIST of stance positions

 private:
  Topic<msg::Path> path_topic_;
  Writer<msg::Path> path_writer_;
  Topic<msg::MarkerArray> marker_topic_;
  Writer<msg::MarkerArray> marker_writer_;
  std::string frame_id_;
  std::vector<msg::PoseStamped> poses_;
  std::vector<msg::Point> base_points_, footholds_;
  std::array<std::vector<msg::Point>, 4> foot_points_;
  std::vector<msg::Marker> markers_;
};

}  // namespace quadmpc::dds
