#pragma once
// The one-line caption of the live view and of the demo's video: what the robot is asked to do
// and how it is doing, e.g.
//   t 12.3 s   walk   cmd vx +0.42 vy +0.00 m/s  yaw +0.00 rad/s   speed +0.40 m/s   solver 98 Hz
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>

namespace quadmpc::sim {

struct CaptionFields {
  double t = 0.0;     // s of simulated time
  std::string phase;  // the demo's phase or the daemon's mode; empty: not known
  std::optional<Eigen::Vector3d> command;  // vx, vy (m/s), yaw rate (rad/s)
  double speed = 0.0;                      // m/s along the trunk's heading
  std::optional<double> solver_rate_hz;    // MPC solves per second
};

std::string format_caption(const CaptionFields& fields);

// The velocity's component along the trunk's heading (its x axis turned into the ground plane).
double heading_speed(const Eigen::Quaterniond& base_to_world, const Eigen::Vector3d& v_world);

}  // namespace quadmpc::sim
