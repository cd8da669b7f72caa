#include "quadmpc/sim/caption.hpp"

#include <cmath>
#include <cstdio>

namespace quadmpc::sim {

std::string format_caption(const CaptionFields& f) {
  char text[256];
  std::string out;
  std::snprintf(text, sizeof text, "t %.1f s", f.t);
  out += text;
  if (!f.phase.empty()) out += "   " + f.phase;
  if (f.command) {
    std::snprintf(text, sizeof text, "   cmd vx %+.2f vy %+.2f m/s  yaw %+.2f rad/s",
                  f.command->x(), f.command->y(), f.command->z());
    out += text;
  }
  std::snprintf(text, sizeof text, "   speed %+.2f m/s", f.speed);
  out += text;
  if (f.solver_rate_hz) {
    std::snprintf(text, sizeof text, "   solver %.0f Hz", *f.solver_rate_hz);
    out += text;
  }
  return out;
}

double heading_speed(const Eigen::Quaterniond& base_to_world, const Eigen::Vector3d& v_world) {
  const Eigen::Vector3d forward = base_to_world * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(forward.y(), forward.x());
  return std::cos(yaw) * v_world.x() + std::sin(yaw) * v_world.y();
}

}  // namespace quadmpc::sim
