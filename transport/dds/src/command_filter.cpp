#include <quadmpc/dds/command_filter.hpp>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <stdexcept>

namespace quadmpc::dds {

namespace {

std::optional<std::string> check_finite(const char* field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  return fmt::format("{} = {} is not finite", field, value);
}

std::optional<std::string> check_magnitude(const char* field, double value, double limit) {
  if (auto bad = check_finite(field, value)) return bad;
  if (std::abs(value) <= limit) return std::nullopt;
  return fmt::format("{} = {} exceeds the limit of {}", field, value, limit);
}

std::optional<std::string> check_range(const char* field, double value, double low, double high) {
  if (auto bad = check_finite(field, value)) return bad;
  if (value >= low && value <= high) return std::nullopt;
  return fmt::format("{} = {} is outside [{}, {}]", field, value, low, high);
}

void require(bool condition, const char* what) {
  if (!condition) throw std::invalid_argument(std::string("CommandLimits: ") + what);
}

void validate_limits(const CommandLimits& l) {
  // Written so that NaN limits fail too.
  require(l.max_forward_speed >= 0.0, "max_forward_speed must be >= 0");
  require(l.max_lateral_speed >= 0.0, "max_lateral_speed must be >= 0");
  require(l.max_yaw_rate >= 0.0, "max_yaw_rate must be >= 0");
  require(l.min_step_period > 0.0 && l.min_step_period <= l.max_step_period,
          "need 0 < min_step_period <= max_step_period");
  require(
      l.min_duty_factor > 0.0 && l.min_duty_factor <= l.max_duty_factor && l.max_duty_factor <= 1.0,
      "need 0 < min_duty_factor <= max_duty_factor <= 1");
  require(l.min_step_height >= 0.0 && l.min_step_height <= l.max_step_height,
          "need 0 <= min_step_height <= max_step_height");
  require(l.min_body_height > 0.0 && l.min_body_height <= l.max_body_height,
          "need 0 < min_body_height <= max_body_height");
  require(l.velocity_timeout_s > 0.0 && std::isfinite(l.velocity_timeout_s),
          "velocity_timeout_s must be positive and finite");
  require(l.velocity_decay_s >= 0.0 && std::isfinite(l.velocity_decay_s),
          "velocity_decay_s must be >= 0 and finite");
}

GaitRequest as_request(const GaitParameters& p) {
  GaitRequest r;
  r.mode = static_cast<std::uint8_t>(p.mode);
  r.gait = static_cast<std::uint8_t>(p.gait);
  r.step_period = p.step_period;
  r.duty_factor = p.duty_factor;
  r.step_height = p.step_height;
  r.body_height = p.body_height;
  return r;
}

}  // namespace

CommandFilter::CommandFilter(const CommandLimits& limits, const GaitParameters& initial,
                             LogSink sink)
    : limits_(limits), sink_(std::move(sink)) {
  validate_limits(limits_);
  if (auto bad = check_gait(as_request(initial))) {
    throw std::invalid_argument("initial gait parameters: " + *bad);
  }
  if (!sink_) sink_ = [](std::string_view line) { spdlog::warn("{}", line); };
  snapshot_.gait = initial;
  initial_ = initial;
  snapshot_.velocity_timeout_s = limits_.velocity_timeout_s;
  snapshot_.velocity_decay_s = limits_.velocity_decay_s;
}

std::optional<std::string> CommandFilter::check_velocity(const TwistRequest& r) const {
  if (auto bad = check_magnitude("linear.x", r.linear[0], limits_.max_forward_speed)) return bad;
  if (auto bad = check_magnitude("linear.y", r.linear[1], limits_.max_lateral_speed)) return bad;
  if (auto bad = check_finite("linear.z", r.linear[2])) return bad;
  if (auto bad = check_finite("angular.x", r.angular[0])) return bad;
  if (auto bad = check_finite("angular.y", r.angular[1])) return bad;
  if (auto bad = check_magnitude("angular.z", r.angular[2], limits_.max_yaw_rate)) return bad;
  return std::nullopt;
}

std::optional<std::string> CommandFilter::check_gait(const GaitRequest& r) const {
  if (r.mode >= kModeCount) return fmt::format("mode = {} is not a known mode", r.mode);
  if (r.gait >= kGaitCount) return fmt::format("gait = {} is not a known gait", r.gait);
  const CommandLimits& l = limits_;
  if (auto bad = check_range("step_period", r.step_period, l.min_step_period, l.max_step_period)) {
    return bad;
  }
  if (auto bad = check_range("duty_factor", r.duty_factor, l.min_duty_factor, l.max_duty_factor)) {
    return bad;
  }
  if (auto bad = check_range("step_height", r.step_height, l.min_step_height, l.max_step_height)) {
    return bad;
  }
  if (auto bad = check_range("body_height", r.body_height, l.min_body_height, l.max_body_height)) {
    return bad;
  }
  if (auto bad = check_velocity(r.velocity)) return "velocity." + *bad;
  return std::nullopt;
}

bool CommandFilter::on_velocity(const TwistRequest& request, std::int64_t now_ns) {
  if (auto bad = check_velocity(request)) {
    reject("cmd_vel", std::move(*bad), now_ns);
    return false;
  }
  snapshot_.velocity = request.velocity();
  snapshot_.velocity_stamp_ns = now_ns;
  snapshot_.has_velocity = true;
  ++snapshot_.sequence;
  return true;
}

bool CommandFilter::on_gait(const GaitRequest& raw, std::int64_t now_ns) {
  // A parameter sent as 0 asks for the robot's default (the filter's initial parameters), so a
  // sender need not know the robot's numbers.
  GaitRequest request = raw;
  if (request.step_period == 0.0) request.step_period = initial_.step_period;
  if (request.duty_factor == 0.0) request.duty_factor = initial_.duty_factor;
  if (request.step_height == 0.0) request.step_height = initial_.step_height;
  if (request.body_height == 0.0) request.body_height = initial_.body_height;
  if (auto bad = check_gait(request)) {
    reject("gait_cmd", std::move(*bad), now_ns);
    return false;
  }
  snapshot_.gait.mode = static_cast<Mode>(request.mode);
  snapshot_.gait.gait = static_cast<Gait>(request.gait);
  snapshot_.gait.step_period = request.step_period;
  snapshot_.gait.duty_factor = request.duty_factor;
  snapshot_.gait.step_height = request.step_height;
  snapshot_.gait.body_height = request.body_height;
  snapshot_.velocity = request.velocity.velocity();
  snapshot_.velocity_stamp_ns = now_ns;
  snapshot_.has_velocity = true;
  ++snapshot_.sequence;
  return true;
}

void CommandFilter::on_estop(bool engage, std::int64_t /*now_ns*/) {
  if (snapshot_.estop_latched == engage) return;
  snapshot_.estop_latched = engage;
  // Forget the velocity either way, so clearing the e-stop never resumes an old walk command.
  snapshot_.has_velocity = false;
  snapshot_.velocity = {};
  ++snapshot_.sequence;
}

void CommandFilter::count_refusal(std::string_view what, std::string reason) {
  ++snapshot_.rejected;
  last_rejection_ = fmt::format("{}: {}", what, reason);
}

void CommandFilter::reject(std::string_view what, std::string reason, std::int64_t now_ns) {
  ++snapshot_.rejected;
  std::uint64_t held_back = 0;
  if (log_limit_.allow(now_ns, held_back)) {
    sink_(fmt::format("rejected {}: {} (previous command stays in force; {} rejected so far{})",
                      what, reason, snapshot_.rejected,
                      held_back > 0 ? fmt::format(", {} not logged", held_back) : ""));
  }
  last_rejection_ = fmt::format("{}: {}", what, reason);
}

}  // namespace quadmpc::dds
