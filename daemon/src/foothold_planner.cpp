#include "quadmpc/daemon/foothold_planner.hpp"

#include <cmath>
#include <stdexcept>

namespace quadmpc::daemon {

FootholdPlanner::FootholdPlanner(const FootholdConfig& config) : config_(config) {
  if (!(config.base_height > 0.0) || !(config.gravity > 0.0) || !(config.max_step_m > 0.0))
    throw std::invalid_argument(
        "FootholdConfig: base_height, gravity and max_step_m must be positive");
  capture_gain_ = config.capture_gain >= 0.0 ? config.capture_gain
                                             : std::sqrt(config.base_height / config.gravity);
}

Eigen::Vector3d FootholdPlanner::foothold(int foot, const FootholdInput& in) const {
  // The hip is where the base will be heading at touchdown, turning at the commanded rate.
  const double yaw = in.base_yaw + in.yaw_rate_cmd * in.time_to_touchdown;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d& hip = config_.hip_offset[foot];
  const Eigen::Vector2d hip_world(c * hip.x() - s * hip.y(), s * hip.x() + c * hip.y());
  const Eigen::Vector2d v = in.velocity.head<2>();
  const Eigen::Vector2d v_cmd = in.velocity_cmd.head<2>();
  const Eigen::Vector2d hip_at_touchdown =
      in.base_position.head<2>() + v_cmd * in.time_to_touchdown + hip_world;

  // v × ω_cmd with ω_cmd = (0, 0, ω): (v_y·ω, −v_x·ω).
  const Eigen::Vector2d v_cross_w(v.y() * in.yaw_rate_cmd, -v.x() * in.yaw_rate_cmd);
  Eigen::Vector2d step = 0.5 * in.stance_duration * v_cmd + capture_gain_ * (v - v_cmd) +
                         0.5 * (config_.base_height / config_.gravity) * v_cross_w;
  const double length = step.norm();
  if (length > config_.max_step_m) step *= config_.max_step_m / length;
  const Eigen::Vector2d p = hip_at_touchdown + step;
  return {p.x(), p.y(), config_.ground_height};
}

}  // namespace quadmpc::daemon
