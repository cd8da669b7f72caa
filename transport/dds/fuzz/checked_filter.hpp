#pragma once
// A CommandFilter under test: every call goes through, and after each one the invariants the
// daemon relies on are asserted (std::abort, for libFuzzer):
// - accepted exactly when check_* finds nothing, and then the command is in force as sent
//   (a 0 gait parameter standing for the initial one);
// - refused: the previous command stays in force, `rejected` counts it, the reason is kept;
// - what is in force is a known mode and gait, finite and within the limits, and so is the
//   velocity the snapshot gives at any later time, zero while the e-stop is latched;
// - the log gets at most 2 x 10 lines in any second however many commands are refused.
// Shared by the fuzz targets of the decoded structs and of the CDR bytes.
#include <quadmpc/dds/command_filter.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <limits>
#include <string_view>

namespace quadmpc::dds::fuzz {

inline void require(bool condition) {
  if (!condition) std::abort();
}

class CheckedFilter {
 public:
  CheckedFilter(const CommandLimits& limits, const GaitParameters& initial)
      : initial_(initial),
        filter_(limits, initial, [this](std::string_view line) { logged(line); }) {}

  void velocity(const TwistRequest& r) {
    const CommandSnapshot before = filter_.snapshot();
    const bool valid = !filter_.check_velocity(r);
    const bool accepted = filter_.on_velocity(r, now_);
    require(accepted == valid);
    if (accepted) require(same(filter_.snapshot().velocity, r.velocity()));
    settled(before, accepted);
  }

  void gait(const GaitRequest& raw) {
    const CommandSnapshot before = filter_.snapshot();
    GaitRequest meant = raw;  // what the sender asks for, a 0 standing for the default
    if (meant.step_period == 0.0) meant.step_period = initial_.step_period;
    if (meant.duty_factor == 0.0) meant.duty_factor = initial_.duty_factor;
    if (meant.step_height == 0.0) meant.step_height = initial_.step_height;
    if (meant.body_height == 0.0) meant.body_height = initial_.body_height;
    const bool valid = !filter_.check_gait(meant);
    const bool accepted = filter_.on_gait(raw, now_);
    require(accepted == valid);
    if (accepted) {
      const GaitParameters& g = filter_.snapshot().gait;
      require(static_cast<std::uint8_t>(g.mode) == meant.mode);
      require(static_cast<std::uint8_t>(g.gait) == meant.gait);
      require(g.step_period == meant.step_period && g.duty_factor == meant.duty_factor);
      require(g.step_height == meant.step_height && g.body_height == meant.body_height);
      require(same(filter_.snapshot().velocity, meant.velocity.velocity()));
    }
    settled(before, accepted);
  }

  void estop(bool engage) {
    const std::uint32_t rejected = filter_.rejected();
    filter_.on_estop(engage, now_);
    require(filter_.snapshot().estop_latched == engage && filter_.rejected() == rejected);
    inForce();
  }

  // Time passes (the monotonic clock never goes back).
  void advance(std::int64_t ns) {
    if (ns > 0 && now_ <= std::numeric_limits<std::int64_t>::max() / 2) now_ += ns;
  }

  const CommandFilter& filter() const { return filter_; }

 private:
  static bool same(const Velocity& a, const Velocity& b) {
    return a.vx == b.vx && a.vy == b.vy && a.yaw_rate == b.yaw_rate;
  }

  void settled(const CommandSnapshot& before, bool accepted) {
    const CommandSnapshot& after = filter_.snapshot();
    if (accepted) {
      require(after.sequence == before.sequence + 1 && after.rejected == before.rejected);
      require(after.has_velocity && after.velocity_stamp_ns == now_);
    } else {
      require(after.rejected == before.rejected + 1 && after.sequence == before.sequence);
      require(same(after.velocity, before.velocity) && after.gait.mode == before.gait.mode &&
              after.gait.gait == before.gait.gait &&
              after.gait.step_period == before.gait.step_period);
      require(!filter_.last_rejection().empty());
    }
    inForce();
  }

  void inForce() const {
    const CommandSnapshot& s = filter_.snapshot();
    const CommandLimits& l = filter_.limits();
    require(static_cast<std::uint8_t>(s.gait.mode) < kModeCount);
    require(static_cast<std::uint8_t>(s.gait.gait) < kGaitCount);
    require(within(s.gait.step_period, l.min_step_period, l.max_step_period));
    require(within(s.gait.duty_factor, l.min_duty_factor, l.max_duty_factor));
    require(within(s.gait.step_height, l.min_step_height, l.max_step_height));
    require(within(s.gait.body_height, l.min_body_height, l.max_body_height));
    // Any time the control thread may ask, even one read before the I/O thread's stamp.
    for (const std::int64_t at :
         {now_ - 1'000'000, now_, now_ + 400'000'000, now_ + 10 * kSecond, now_ + 1000 * kSecond}) {
      const Velocity v = s.velocity_at(at);
      require(within(v.vx, -l.max_forward_speed, l.max_forward_speed));
      require(within(v.vy, -l.max_lateral_speed, l.max_lateral_speed));
      require(within(v.yaw_rate, -l.max_yaw_rate, l.max_yaw_rate));
      if (s.estop_latched || !s.has_velocity)
        require(v.vx == 0.0 && v.vy == 0.0 && v.yaw_rate == 0.0);
    }
  }

  static bool within(double x, double lo, double hi) {
    return std::isfinite(x) && x >= lo && x <= hi;
  }

  void logged(std::string_view line) {
    require(!line.empty());
    while (!log_times_.empty() && log_times_.front() <= now_ - kSecond) log_times_.pop_front();
    log_times_.push_back(now_);
    require(log_times_.size() <= 20);
  }

  static constexpr std::int64_t kSecond = 1'000'000'000;
  GaitParameters initial_;
  std::int64_t now_ = 1'000'000'000;
  std::deque<std::int64_t> log_times_;
  CommandFilter filter_;
};

}  // namespace quadmpc::dds::fuzz
