#include "quadmpc/daemon/command_log.hpp"

#include <cmath>

#include <fmt/format.h>

namespace quadmpc::daemon {
namespace {

constexpr std::int64_t kVelocityLinePeriodNs = 1'000'000'000;
constexpr double kSameVelocity = 0.005;  // m/s, rad/s: what "%.2f" would print alike

bool sameKind(const dds::CommandSnapshot& a, const dds::CommandSnapshot& b) {
  return a.gait.mode == b.gait.mode && a.gait.gait == b.gait.gait &&
         a.estop_latched == b.estop_latched;
}

bool sameVelocity(const dds::CommandSnapshot& a, const dds::CommandSnapshot& b) {
  return std::abs(a.velocity.vx - b.velocity.vx) < kSameVelocity &&
         std::abs(a.velocity.vy - b.velocity.vy) < kSameVelocity &&
         std::abs(a.velocity.yaw_rate - b.velocity.yaw_rate) < kSameVelocity;
}

}  // namespace

std::string CommandLog::line(const dds::CommandSnapshot& c) {
  std::string text =
      fmt::format("command: mode {} gait {} v ({:.2f}, {:.2f}, {:.2f}) e-stop {}",
                  dds::to_string(c.gait.mode), dds::to_string(c.gait.gait), c.velocity.vx,
                  c.velocity.vy, c.velocity.yaw_rate, c.estop_latched ? "latched" : "clear");
  if (repeats_ > 0) text += fmt::format(" ({} more accepted since the last line)", repeats_);
  repeats_ = 0;
  pending_ = false;
  logged_ = c;
  have_logged_ = true;
  return text;
}

std::optional<std::string> CommandLog::accepted(const dds::CommandSnapshot& c,
                                                std::int64_t now_ns) {
  if (!have_logged_ || !sameKind(c, logged_)) {
    logged_ns_ = now_ns;
    return line(c);
  }
  if (sameVelocity(c, logged_)) {
    ++repeats_;
    pending_ = false;  // back to what the last line said
    return std::nullopt;
  }
  if (now_ns - logged_ns_ >= kVelocityLinePeriodNs) {
    logged_ns_ = now_ns;
    return line(c);
  }
  ++repeats_;
  pending_ = true;
  pending_command_ = c;
  return std::nullopt;
}

std::optional<std::string> CommandLog::poll(std::int64_t now_ns) {
  if (!pending_ || now_ns - logged_ns_ < kVelocityLinePeriodNs) return std::nullopt;
  logged_ns_ = now_ns;
  --repeats_;  // the held-back command gets its line now
  return line(pending_command_);
}

}  // namespace quadmpc::daemon
