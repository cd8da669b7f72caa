#pragma once
// The simulator's view of config/<robot>.yaml: the motor table (buses:, motors:, parsed by
// transport/can), the robot: section (URDF, frames, armature, standing pose) and the simulator:
// section (physics, IMU, motor emulators, ground-truth rate). Every key is documented in
// tools/sim/README.md. Loading throws SimConfigError naming the file and the key.
#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/can/motor_table.hpp"

namespace quadmpc::sim {

class SimConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StandingPose {
  std::array<double, 3> base_position{0.0, 0.0, 0.3};
  std::array<double, 4> base_orientation_xyzw{0.0, 0.0, 0.0, 1.0};
  std::map<std::string, double> joints;  // rad; joints not listed start at 0
};

struct RobotSection {
  std::string urdf_path;          // resolved against the config file's folder
  std::string imu_link;           // the IMU's frame (a link fixed to the base)
  std::vector<std::string> feet;  // foot links, in the controller's foot order
  double armature = 0.0;          // kg m^2 on every moving joint
  // m; spheres of this radius at the feet that have no primitive collision shape of their own.
  // Absent (or 0): the feet keep what the URDF has, and a foot with nothing is refused.
  std::optional<double> foot_radius;
  // Folders for package:// mesh URIs (robot.mesh_search_path, resolved against the config
  // file's folder; quadmpc-sim's --mesh-path folders come first).
  std::vector<std::string> mesh_search_path;
  StandingPose standing_pose;
};

struct ImuSettings {
  double rate_hz = 1000.0;
  double gyro_noise = 0.0;         // rad/s, standard deviation of white noise per axis
  double accel_noise = 0.0;        // m/s^2
  double orientation_noise = 0.0;  // rad, per axis of a small random rotation
  std::array<double, 3> gyro_bias{};
  std::array<double, 3> accel_bias{};
  unsigned seed = 1;
};

struct MotorSettings {
  double pd_rate_hz = 10'000.0;
  double can_timeout_s = 0.1;
  double torque_limit = 0.0;  // N m at the motor; 0: the motor's torque range
  double ambient_c = 25.0;
};

struct SimulatorSection {
  double timestep = 0.001;  // s
  double friction = 0.8;
  double initial_height_offset = 0.0;  // m above the standing pose's base height at t = 0
  // The ground's shape (tools/sim/mujoco/include/quadmpc/sim/mujoco/terrain.hpp): "flat",
  // "step:height=0.05", "slope:angle=15", "stairs:rise=0.04,run=0.25", "rough:amplitude=0.03".
  // The robot starts on the surface under its start (raised by a step-down's platform).
  std::string terrain = "flat";
  double ground_truth_rate_hz = 500.0;  // CSV rows and the ground-truth topic
  ImuSettings imu;
  MotorSettings motors;
  // Not a YAML key: tools that pick free udp:// ports set it, so that a port another process
  // took first fails the simulator's start (CanOpenError) instead of joining that process's bus.
  bool udp_hub_only = false;
};

struct SimConfig {
  std::string path;  // the file it came from
  can::MotorTable motors;
  RobotSection robot;
  SimulatorSection simulator;
};

// Parses the YAML text; config_dir resolves robot.urdf. source names it in error messages.
SimConfig parse_sim_config(const std::string& yaml_text, const std::string& config_dir,
                           const std::string& source);
SimConfig load_sim_config(const std::string& path);

// Applies `--bus NAME=SPEC` overrides: each replaces the spec of the bus called NAME. Throws
// SimConfigError for a malformed override or an unknown bus name.
void apply_bus_overrides(SimConfig& config, const std::vector<std::string>& overrides);

}  // namespace quadmpc::sim
