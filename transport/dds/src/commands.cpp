#include <quadmpc/dds/commands.hpp>

#include <algorithm>

namespace quadmpc::dds {

const char* to_string(Mode mode) noexcept {
  switch (mode) {
    case Mode::kPassive:
      return "passive";
    case Mode::kDamping:
      return "damping";
    case Mode::kStandUp:
      return "stand_up";
    case Mode::kStand:
      return "stand";
    case Mode::kLocomote:
      return "locomote";
    case Mode::kSitDown:
      return "sit_down";
  }
  return "unknown";
}

const char* to_string(Gait gait) noexcept {
  switch (gait) {
    case Gait::kStand:
      return "stand";
    case Gait::kTrot:
      return "trot";
    case Gait::kWalk:
      return "walk";
    case Gait::kPace:
      return "pace";
    case Gait::kBound:
      return "bound";
    case Gait::kPronk:
      return "pronk";
  }
  return "unknown";
}

namespace {
double age_seconds(std::int64_t now_ns, std::int64_t stamp_ns) noexcept {
  return static_cast<double>(now_ns - stamp_ns) * 1e-9;
}
}  // namespace

bool CommandSnapshot::velocity_timed_out(std::int64_t now_ns) const noexcept {
  return has_velocity && age_seconds(now_ns, velocity_stamp_ns) > velocity_timeout_s;
}

Velocity CommandSnapshot::velocity_at(std::int64_t now_ns) const noexcept {
  if (estop_latched || !has_velocity) return {};
  const double age = age_seconds(now_ns, velocity_stamp_ns);
  // Compared before subtracting: a build that fuses the age's multiply into the subtraction
  // (-march=native, FMA) put a command exactly at its timeout a rounding error past it.
  if (age <= velocity_timeout_s) return velocity;
  if (velocity_decay_s <= 0.0) return {};
  const double scale = std::max(0.0, 1.0 - (age - velocity_timeout_s) / velocity_decay_s);
  return {velocity.vx * scale, velocity.vy * scale, velocity.yaw_rate * scale};
}

}  // namespace quadmpc::dds
