#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/topic_names.hpp>
#include <quadmpc/dds/viewer_writers.hpp>

#include <cstring>

namespace quadmpc::dds {
namespace {

// visualization_msgs/Marker constants.
constexpr std::int32_t kLineStrip = 4, kSphereList = 7, kAdd = 0;

msg::Marker blankMarker() {
  msg::Marker m;
  std::memset(&m, 0, sizeof m);
  m.pose.orientation.w = 1.0;
  m.ns = borrow("");
  m.texture_resource = borrow("");
  m.texture.header.frame_id = borrow("");
  m.texture.format = borrow("");
  m.text = borrow("");
  m.mesh_resource = borrow("");
  m.mesh_file.filename = borrow("");
  return m;
}

}  // namespace

RobotDescriptionWriter::RobotDescriptionWriter(const Participant& participant, std::string urdf)
    : topic_(participant, topics::kRobotDescription),
      writer_(participant, topic_, Qos::latched()),
      urdf_(std::move(urdf)) {
  msg::String m;
  m.data = borrow(urdf_);
  if (const auto written = writer_.write(m); !written)
    throw DdsError("write robot_description", written.failure().code);
}

TransformWriter::TransformWriter(const Participant& participant)
    : topic_(participant, topics::kTf), writer_(participant, topic_, Qos::viewer()) {}

Status TransformWriter::publish(std::int64_t stamp_ns, std::span<const FrameTransform> transforms) {
  stamped_.resize(transforms.size());
  for (std::size_t i = 0; i < transforms.size(); ++i) {
    const FrameTransform& t = transforms[i];
    msg::TransformStamped& s = stamped_[i];
    s.header.stamp = to_time(stamp_ns);
    s.header.frame_id = borrow(t.parent);
    s.child_frame_id = borrow(t.child);
    s.transform.translation = to_vector(t.translation);
    s.transform.rotation = to_quaternion(t.rotation_wxyz);
  }
  msg::TFMessage m;
  borrow(m.transforms, std::span(stamped_));
  return writer_.write(m);
}

PlanViewWriter::PlanViewWriter(const Participant& participant, std::string frame_id)
    : path_topic_(participant, topics::kPlanPath),
      path_writer_(participant, path_topic_, Qos::viewer()),
      marker_topic_(participant, topics::kPlanMarkers),
      marker_writer_(participant, marker_topic_, Qos::viewer()),
      frame_id_(std::move(frame_id)) {}

Status PlanViewWriter::publish(std::int64_t stamp_ns, double dt, std::span<const PlanKnot> knots) {
  const auto dt_ns = static_cast<std::int64_t>(dt * 1e9);
  poses_.resize(knots.size());
  base_points_.resize(knots.size());
  footholds_.clear();
  for (auto& f : foot_points_) f.resize(knots.size());
  for (std::size_t k = 0; k < knots.size(); ++k) {
    const PlanKnot& knot = knots[k];
    poses_[k].header.stamp = to_time(stamp_ns + static_cast<std::int64_t>(k) * dt_ns);
    poses_[k].header.frame_id = borrow(frame_id_);
    poses_[k].pose = {to_point(knot.base_position), to_quaternion(knot.base_orientation_wxyz)};
    base_points_[k] = to_point(knot.base_position);
    for (std::size_t foot = 0; foot < 4; ++foot) {
      foot_points_[foot][k] = to_point(knot.feet[foot]);
      const std::uint8_t previous = k > 0 ? knots[k - 1].contact_mask : 0;
      if (startsStance(previous, knot.contact_mask, static_cast<int>(foot)))
        footholds_.push_back(to_point(knot.feet[foot]));
    }
  }
  msg::Path path;
  path.header.stamp = to_time(stamp_ns);
  path.header.frame_id = borrow(frame_id_);
  borrow(path.poses, std::span(poses_));
  if (auto written = path_writer_.write(path); !written) return written;

  // Markers last half a second: a plan that stops coming (the MPC stopped) fades from view.
  const auto marker = [&](const char* ns, std::int32_t id, std::int32_t type, double width,
                          msg::ColorRGBA color, std::vector<msg::Point>& points) {
    msg::Marker m = blankMarker();
    m.header.stamp = to_time(stamp_ns);
    m.header.frame_id = borrow(frame_id_);
    m.ns = borrow(ns);
    m.id = id;
    m.type = type;
    m.action = kAdd;
    m.scale = {width, width, width};
    m.color = color;
    m.lifetime.nanosec = 500'000'000;
    borrow(m.points, std::span(points));
    return m;
  };
  markers_.clear();
  markers_.push_back(
      marker(kBasePath, 0, kLineStrip, 0.01, {0.2f, 0.4f, 1.0f, 1.0f}, base_points_));
  static constexpr std::array<msg::ColorRGBA, 4> kFootColours = {
      msg::ColorRGBA{1.0f, 0.3f, 0.3f, 1.0f}, msg::ColorRGBA{0.3f, 0.8f, 0.3f, 1.0f},
      msg::ColorRGBA{1.0f, 0.7f, 0.2f, 1.0f}, msg::ColorRGBA{0.6f, 0.4f, 1.0f, 1.0f}};
  for (std::int32_t foot = 0; foot < 4; ++foot)
    markers_.push_back(
        marker(kSwing, foot, kLineStrip, 0.005, kFootColours[foot], foot_points_[foot]));
  markers_.push_back(
      marker(kFootholds, 0, kSphereList, 0.03, {0.1f, 0.9f, 0.9f, 0.9f}, footholds_));
  msg::MarkerArray array;
  borrow(array.markers, std::span(markers_));
  return marker_writer_.write(array);
}

}  // namespace quadmpc::dds
