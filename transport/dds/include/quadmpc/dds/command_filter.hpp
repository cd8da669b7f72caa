#pragma once
// Validates incoming commands and keeps the command in force. Free of DDS so it can be unit
// tested directly; CommandInput feeds it from the DDS readers.
//
// A request with a NaN, an infinity or a value beyond CommandLimits is rejected whole: one log
// line (at most 10 a second: a flood is counted, not logged line by line), the rejection
// counter goes up, and the previous command stays in force.
#include <quadmpc/dds/command_limits.hpp>
#include <quadmpc/dds/commands.hpp>
#include <quadmpc/dds/log_rate_limiter.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace quadmpc::dds {

class CommandFilter {
 public:
  using LogSink = std::function<void(std::string_view line)>;

  // Throws std::invalid_argument when the limits themselves are inconsistent (min > max, NaN,
  // negative timeout) or `initial` breaks them. Without a sink, rejections go to spdlog::warn.
  explicit CommandFilter(const CommandLimits& limits, const GaitParameters& initial = {},
                         LogSink sink = {});

  // true when accepted; `now_ns` is the CLOCK_MONOTONIC arrival time.
  bool on_velocity(const TwistRequest& request, std::int64_t now_ns);
  bool on_gait(const GaitRequest& request, std::int64_t now_ns);
  // engage: latch the e-stop; !engage: clear it. E-stop requests are never rejected.
  void on_estop(bool engage, std::int64_t now_ns);

  // A command refused before validation (by the command lease): counted and kept as the last
  // rejection like any other, but not logged here; the caller rate-limits its own log line.
  void count_refusal(std::string_view what, std::string reason);

  const CommandSnapshot& snapshot() const noexcept { return snapshot_; }
  std::uint32_t rejected() const noexcept { return snapshot_.rejected; }
  // Why the most recent rejection happened (empty before the first one).
  const std::string& last_rejection() const noexcept { return last_rejection_; }
  const CommandLimits& limits() const noexcept { return limits_; }

  // The reason `request` would be rejected, or nothing when it is acceptable.
  std::optional<std::string> check_velocity(const TwistRequest& request) const;
  std::optional<std::string> check_gait(const GaitRequest& request) const;

 private:
  GaitParameters initial_;  // what a 0 in a gait command stands for
  void reject(std::string_view what, std::string reason, std::int64_t now_ns);

  CommandLimits limits_;
  LogSink sink_;
  CommandSnapshot snapshot_;
  std::string last_rejection_;
  LogRateLimiter log_limit_;
};

}  // namespace quadmpc::dds
