#include "quadmpc/sim/sim_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace quadmpc::sim {
namespace {

// Reads sections with error messages that name the file and the full key path.
class Section {
 public:
  Section(YAML::Node node, std::string source, std::string path)
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw SimConfigError(source_ + ": " + path_ + "." + key + ": " + what);
  }
  bool has(const std::string& key) const { return node_[key].IsDefined(); }

  double number(const std::string& key, double fallback, double min, double max) const {
    const YAML::Node value = node_[key];
    if (!value.IsDefined()) return fallback;
    double x = 0.0;
    try {
      x = value.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
    if (!std::isfinite(x) || x < min || x > max) {
      std::ostringstream range;
      range << "must be within [" << min << ", " << max << "], got " << value.as<std::string>();
      fail(key, range.str());
    }
    return x;
  }
  std::string text(const std::string& key) const {
    const YAML::Node value = node_[key];
    if (!value.IsDefined()) fail(key, "missing");
    if (!value.IsScalar()) fail(key, "expected a string");
    return value.as<std::string>();
  }
  template <std::size_t N>
  std::array<double, N> vector(const std::string& key, std::array<double, N> fallback) const {
    const YAML::Node value = node_[key];
    if (!value.IsDefined()) return fallback;
    if (!value.IsSequence() || value.size() != N) {
      fail(key, "expected a list of " + std::to_string(N) + " numbers");
    }
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) {
      try {
        out[i] = value[i].as<double>();
      } catch (const YAML::Exception&) {
        fail(key, "expected a list of " + std::to_string(N) + " numbers");
      }
      if (!std::isfinite(out[i])) fail(key, "must be finite");
    }
    return out;
  }
  Section child(const std::string& key, bool required) const {
    const YAML::Node value = node_[key];
    if (!value.IsDefined()) {
      if (required) fail(key, "missing section");
      return Section(YAML::Node(YAML::NodeType::Map), source_, path_ + "." + key);
    }
    if (!value.IsMap()) fail(key, "expected a mapping");
    return Section(value, source_, path_ + "." + key);
  }
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string source_;
  std::string path_;
};

std::string resolved_against(const std::string& path, const std::string& config_dir) {
  return (!path.empty() && path.front() == '/') ? path : config_dir + "/" + path;
}

RobotSection parse_robot(const Section& s, const std::string& config_dir) {
  RobotSection robot;
  const std::string urdf = s.text("urdf");
  robot.urdf_path = resolved_against(urdf, config_dir);
  robot.imu_link = s.text("imu_link");
  const YAML::Node feet = s.node()["feet"];
  if (!feet.IsDefined() || !feet.IsSequence() || feet.size() == 0) {
    s.fail("feet", "expected a list of foot link names");
  }
  for (const auto& foot : feet) robot.feet.push_back(foot.as<std::string>());
  robot.armature = s.number("armature", 0.0, 0.0, 10.0);
  // The daemon's range; 0 is its "not set".
  const double foot_radius = s.number("foot_radius", 0.0, 0.0, 0.2);
  if (foot_radius > 0.0) robot.foot_radius = foot_radius;
  const YAML::Node search = s.node()["mesh_search_path"];
  if (search.IsDefined()) {
    if (!search.IsSequence()) s.fail("mesh_search_path", "expected a list of folders");
    for (const auto& dir : search) {
      if (!dir.IsScalar() || dir.as<std::string>().empty()) {
        s.fail("mesh_search_path", "expected a list of folders");
      }
      robot.mesh_search_path.push_back(resolved_against(dir.as<std::string>(), config_dir));
    }
  }
  const Section pose = s.child("standing_pose", true);
  robot.standing_pose.base_position =
      pose.vector<3>("base_position", robot.standing_pose.base_position);
  robot.standing_pose.base_orientation_xyzw =
      pose.vector<4>("base_orientation_xyzw", robot.standing_pose.base_orientation_xyzw);
  const auto& q = robot.standing_pose.base_orientation_xyzw;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > 1e-6) pose.fail("base_orientation_xyzw", "must be a unit quaternion");
  const Section joints = pose.child("joints", true);
  for (const auto& entry : joints.node()) {
    const std::string name = entry.first.as<std::string>();
    robot.standing_pose.joints[name] = joints.number(name, 0.0, -100.0, 100.0);
  }
  return robot;
}

SimulatorSection parse_simulator(const Section& s) {
  SimulatorSection sim;
  sim.timestep = s.number("timestep", sim.timestep, 1e-5, 0.01);
  sim.friction = s.number("friction", sim.friction, 0.0, 10.0);
  sim.initial_height_offset =
      s.number("initial_height_offset", sim.initial_height_offset, -1.0, 10.0);
  sim.ground_truth_rate_hz = s.number("ground_truth_rate_hz", sim.ground_truth_rate_hz, 1.0, 1e5);
  if (s.node()["terrain"].IsDefined()) sim.terrain = s.text("terrain");
  const Section imu = s.child("imu", false);
  sim.imu.rate_hz = imu.number("rate_hz", sim.imu.rate_hz, 1.0, 1e5);
  sim.imu.gyro_noise = imu.number("gyro_noise", 0.0, 0.0, 10.0);
  sim.imu.accel_noise = imu.number("accel_noise", 0.0, 0.0, 100.0);
  sim.imu.orientation_noise = imu.number("orientation_noise", 0.0, 0.0, 1.0);
  sim.imu.gyro_bias = imu.vector<3>("gyro_bias", sim.imu.gyro_bias);
  sim.imu.accel_bias = imu.vector<3>("accel_bias", sim.imu.accel_bias);
  sim.imu.seed = static_cast<unsigned>(imu.number("seed", 1.0, 0.0, 4294967295.0));
  const Section motors = s.child("motors", false);
  sim.motors.pd_rate_hz = motors.number("pd_rate_hz", sim.motors.pd_rate_hz, 1.0, 1e6);
  sim.motors.can_timeout_s = motors.number("can_timeout_s", sim.motors.can_timeout_s, 0.0, 100.0);
  sim.motors.torque_limit = motors.number("torque_limit", 0.0, 0.0, 1e4);
  sim.motors.ambient_c = motors.number("ambient_c", sim.motors.ambient_c, -50.0, 100.0);
  return sim;
}

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

}  // namespace

SimConfig parse_sim_config(const std::string& yaml_text, const std::string& config_dir,
                           const std::string& source) {
  SimConfig config;
  config.path = source;
  try {
    config.motors = can::parse_motor_table(yaml_text, source);
  } catch (const can::MotorConfigError& e) {
    throw SimConfigError(e.what());
  }
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw SimConfigError(source + ": " + e.what());
  }
  const Section top(root, source, "");
  auto fail_top = [&](const std::string& key) {
    throw SimConfigError(source + ": missing section '" + key + ":'");
  };
  if (!root["robot"].IsDefined()) fail_top("robot");
  if (!root["simulator"].IsDefined()) fail_top("simulator");
  try {
    config.robot = parse_robot(Section(root["robot"], source, "robot"), config_dir);
    config.simulator = parse_simulator(Section(root["simulator"], source, "simulator"));
  } catch (const YAML::Exception& e) {
    throw SimConfigError(source + ": " + e.what());
  }
  for (const auto& [joint, angle] : config.robot.standing_pose.joints) {
    if (config.motors.find_joint(joint) < 0) {
      throw SimConfigError(source + ": robot.standing_pose.joints." + joint +
                           ": no motor drives this joint");
    }
  }
  return config;
}

SimConfig load_sim_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SimConfigError("cannot read config file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_sim_config(text.str(), folder_of(path), path);
}

void apply_bus_overrides(SimConfig& config, const std::vector<std::string>& overrides) {
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw SimConfigError("--bus '" + item + "': expected NAME=SPEC");
    }
    const std::string name = item.substr(0, eq);
    const int bus = config.motors.find_bus(name);
    if (bus < 0) throw SimConfigError("--bus '" + item + "': no bus named '" + name + "'");
    config.motors.buses[static_cast<std::size_t>(bus)].spec = item.substr(eq + 1);
  }
}

}  // namespace quadmpc::sim
