// Commands to the daemon: gait/mode changes, walking, e-stop.
#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/topic_names.hpp>
#include <quadmpc/dds/writer.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <map>
#include <thread>

#include "actions.hpp"

namespace quadmpc::ctl {

namespace {

using namespace std::chrono_literals;

// ROS 2 stamps headers with the system clock; a user comparing with `ros2 topic echo` expects
// that.
dds::msg::Time wall_clock_now() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return dds::to_time(static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec);
}

void warn_no_daemon(const Context& context, const std::string& topic) {
  fmt::print(stderr,
             "warning: no daemon subscribed to {} on domain {} within {:.1f} s; is quadmpc "
             "running, and does CYCLONEDDS_URI point at the same network config?\n",
             topic, context.participant.domain(),
             std::chrono::duration<double>(context.discovery_wait).count());
}

// Writes one command: waits for the daemon's reader, writes, waits for its acknowledgement.
template <class T>
int send_once(Context& context, dds::Writer<T>& writer, const T& message,
              const std::string& topic) {
  const bool seen = writer.wait_for_readers(1, context.discovery_wait);
  if (!seen) warn_no_daemon(context, topic);
  if (auto written = writer.write(message); !written) {
    fmt::print(stderr, "error: {}\n", written.failure().message());
    return kFailure;
  }
  if (seen) (void)writer.wait_for_acks(1000ms);
  return seen ? kOk : kNoDaemon;
}

dds::Gait parse_gait(const std::string& name) {
  static const std::map<std::string, dds::Gait> gaits = {
      {"stand", dds::Gait::kStand}, {"trot", dds::Gait::kTrot},   {"walk", dds::Gait::kWalk},
      {"pace", dds::Gait::kPace},   {"bound", dds::Gait::kBound}, {"pronk", dds::Gait::kPronk}};
  const auto it = gaits.find(name);
  if (it == gaits.end()) {
    throw UsageError("unknown gait '" + name + "' (stand, trot, walk, pace, bound, pronk)");
  }
  return it->second;
}

dds::GaitParameters gait_from(const Cli& cli, dds::Mode mode, dds::Gait gait) {
  dds::GaitParameters p;
  p.mode = mode;
  p.gait = gait;
  // Unset parameters go out as 0: the daemon's configured default.
  p.step_period = cli.number("period", 0.0);
  p.duty_factor = cli.number("duty", 0.0);
  p.step_height = cli.number("step-height", 0.0);
  p.body_height = cli.number("body-height", 0.0);
  return p;
}

}  // namespace

int send_mode(Context& context, const Cli& cli) {
  cli.allow_only({"domain", "wait", "body-height"});
  static const std::map<std::string, dds::Mode> modes = {
      {"stand", dds::Mode::kStand}, {"sit", dds::Mode::kSitDown}, {"damp", dds::Mode::kDamping}};
  const dds::Mode mode = modes.at(cli.command());
  dds::msg::GaitCommand message = dds::to_gait_command(gait_from(cli, mode, dds::Gait::kStand), {});
  message.header.stamp = wall_clock_now();
  dds::Topic<dds::msg::GaitCommand> topic(context.participant, dds::topics::kGaitCommand);
  dds::Writer<dds::msg::GaitCommand> writer(context.participant, topic, dds::Qos::command());
  return send_once(context, writer, message, topic.name());
}

int walk(Context& context, const Cli& cli) {
  cli.allow_only({"domain", "wait", "vx", "vy", "yaw", "gait", "period", "duty", "step-height",
                  "body-height", "duration", "rate", "once"});
  const dds::Velocity velocity{cli.number("vx", 0.0), cli.number("vy", 0.0),
                               cli.number("yaw", 0.0)};
  const dds::Gait gait = parse_gait(cli.text("gait", "trot"));
  const double duration = cli.number("duration", 0.0);  // 0: until interrupted
  const double rate = cli.number("rate", 10.0);
  if (rate <= 0.0) throw UsageError("--rate must be positive");

  dds::Topic<dds::msg::GaitCommand> gait_topic(context.participant, dds::topics::kGaitCommand);
  dds::Topic<dds::msg::Twist> twist_topic(context.participant, dds::topics::kCmdVel);
  dds::Writer<dds::msg::GaitCommand> gait_writer(context.participant, gait_topic,
                                                 dds::Qos::command());
  dds::Writer<dds::msg::Twist> twist_writer(context.participant, twist_topic, dds::Qos::command());

  dds::msg::GaitCommand command =
      dds::to_gait_command(gait_from(cli, dds::Mode::kLocomote, gait), velocity);
  command.header.stamp = wall_clock_now();
  const int first = send_once(context, gait_writer, command, gait_topic.name());
  if (first == kFailure) return first;
  const dds::msg::Twist twist = dds::to_twist(velocity);
  if (cli.has("once")) {
    return std::max(first, send_once(context, twist_writer, twist, twist_topic.name()));
  }

  // The daemon stops a velocity that is not refreshed within its timeout (0.5 s by default),
  // so keep sending until the duration is up or the user interrupts; then stop explicitly.
  (void)twist_writer.wait_for_readers(1, context.discovery_wait);
  const auto period = std::chrono::duration<double>(1.0 / rate);
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  while (!context.interrupted.load()) {
    if (duration > 0.0 &&
        std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(duration)) {
      break;
    }
    if (auto written = twist_writer.write(twist); !written) {
      fmt::print(stderr, "error: {}\n", written.failure().message());
      return kFailure;
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  (void)twist_writer.write(dds::to_twist({}));
  (void)twist_writer.wait_for_acks(1000ms);
  return first;
}

int send_estop(Context& context, bool engage, const Cli& cli) {
  cli.allow_only({"domain", "wait", "reason"});
  const std::string reason = cli.text("reason", engage ? "quadmpc-ctl estop" : "");
  dds::msg::EStop message{};
  message.header.stamp = wall_clock_now();
  message.header.frame_id = dds::borrow("");
  message.engage = engage;
  message.reason = dds::borrow(reason);
  dds::Topic<dds::msg::EStop> topic(context.participant, dds::topics::kEStop);
  dds::Writer<dds::msg::EStop> writer(context.participant, topic, dds::Qos::command());
  return send_once(context, writer, message, topic.name());
}

}  // namespace quadmpc::ctl
