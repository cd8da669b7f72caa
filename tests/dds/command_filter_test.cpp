// CommandFilter without DDS: what is accepted, what is rejected and what stays in force.
#include <gtest/gtest.h>

#include <quadmpc/dds/command_filter.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmpc::dds {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class CommandFilterTest : public ::testing::Test {
 protected:
  CommandFilter make(const CommandLimits& limits = {}) {
    return CommandFilter(limits, {}, [this](std::string_view line) { log_.emplace_back(line); });
  }
  static TwistRequest twist(double vx, double vy, double yaw) {
    TwistRequest t;
    t.linear[0] = vx;
    t.linear[1] = vy;
    t.angular[2] = yaw;
    return t;
  }
  static GaitRequest trot() {
    GaitRequest g;
    g.mode = 4;
    g.gait = 1;
    g.step_period = 0.4;
    g.duty_factor = 0.5;
    g.step_height = 0.1;
    g.body_height = 0.3;
    g.velocity = twist(0.3, 0.0, 0.1);
    return g;
  }
  std::vector<std::string> log_;
};

TEST_F(CommandFilterTest, AcceptedVelocityBecomesTheCommandInForce) {
  CommandFilter filter = make();
  EXPECT_TRUE(filter.on_velocity(twist(0.4, -0.2, 0.7), 1'000));
  const CommandSnapshot& s = filter.snapshot();
  EXPECT_EQ(s.velocity.vx, 0.4);
  EXPECT_EQ(s.velocity.vy, -0.2);
  EXPECT_EQ(s.velocity.yaw_rate, 0.7);
  EXPECT_EQ(s.velocity_stamp_ns, 1'000);
  EXPECT_TRUE(s.has_velocity);
  EXPECT_EQ(s.sequence, 1u);
  EXPECT_EQ(filter.rejected(), 0u);
  EXPECT_TRUE(log_.empty());
}

TEST_F(CommandFilterTest, NonFiniteInAnyTwistComponentIsRejectedWithOneLogLine) {
  CommandFilter filter = make();
  ASSERT_TRUE(filter.on_velocity(twist(0.1, 0.2, 0.3), 5));
  const char* names[6] = {"linear.x",  "linear.y",  "linear.z",
                          "angular.x", "angular.y", "angular.z"};
  // A second apart, so that the log's rate limit (10 lines a second) lets every line through.
  std::int64_t now = 0;
  for (int component = 0; component < 6; ++component) {
    for (double bad : {kNaN, kInf, -kInf}) {
      TwistRequest t = twist(0.0, 0.0, 0.0);
      (component < 3 ? t.linear[component] : t.angular[component - 3]) = bad;
      const std::size_t lines_before = log_.size();
      const std::uint32_t rejected_before = filter.rejected();
      now += 1'000'000'000;
      EXPECT_FALSE(filter.on_velocity(t, now));
      EXPECT_EQ(log_.size(), lines_before + 1);
      EXPECT_EQ(filter.rejected(), rejected_before + 1);
      EXPECT_NE(log_.back().find(names[component]), std::string::npos) << log_.back();
      EXPECT_NE(filter.last_rejection().find(names[component]), std::string::npos);
    }
  }
  EXPECT_EQ(filter.rejected(), 18u);
  // The first command is still in force, with its original stamp.
  EXPECT_EQ(filter.snapshot().velocity.vx, 0.1);
  EXPECT_EQ(filter.snapshot().velocity.vy, 0.2);
  EXPECT_EQ(filter.snapshot().velocity.yaw_rate, 0.3);
  EXPECT_EQ(filter.snapshot().velocity_stamp_ns, 5);
  EXPECT_EQ(filter.snapshot().sequence, 1u);
}

TEST_F(CommandFilterTest, SpeedLimitsAreInclusiveAndSymmetric) {
  CommandLimits limits;
  limits.max_forward_speed = 0.8;
  limits.max_lateral_speed = 0.3;
  limits.max_yaw_rate = 1.2;
  CommandFilter filter = make(limits);
  EXPECT_TRUE(filter.on_velocity(twist(0.8, -0.3, -1.2), 1));
  EXPECT_TRUE(filter.on_velocity(twist(-0.8, 0.3, 1.2), 2));
  EXPECT_FALSE(filter.on_velocity(twist(std::nextafter(0.8, 1.0), 0.0, 0.0), 3));
  EXPECT_FALSE(filter.on_velocity(twist(0.0, -0.30001, 0.0), 4));
  EXPECT_FALSE(filter.on_velocity(twist(0.0, 0.0, 1.21), 5));
  EXPECT_EQ(filter.rejected(), 3u);
  EXPECT_EQ(filter.snapshot().velocity.vx, -0.8);
  EXPECT_EQ(log_.size(), 3u);
}

TEST_F(CommandFilterTest, GaitCommandSetsModeGaitAndVelocity) {
  CommandFilter filter = make();
  ASSERT_TRUE(filter.on_gait(trot(), 42));
  const CommandSnapshot& s = filter.snapshot();
  EXPECT_EQ(s.gait.mode, Mode::kLocomote);
  EXPECT_EQ(s.gait.gait, Gait::kTrot);
  EXPECT_EQ(s.gait.step_period, 0.4);
  EXPECT_EQ(s.gait.duty_factor, 0.5);
  EXPECT_EQ(s.gait.step_height, 0.1);
  EXPECT_EQ(s.gait.body_height, 0.3);
  EXPECT_EQ(s.velocity.vx, 0.3);
  EXPECT_EQ(s.velocity.yaw_rate, 0.1);
  EXPECT_EQ(s.velocity_stamp_ns, 42);
}

TEST_F(CommandFilterTest, ZeroGaitParametersMeanTheRobotsDefaults) {
  GaitParameters defaults;
  defaults.step_period = 0.45;
  defaults.duty_factor = 0.55;
  defaults.step_height = 0.07;
  defaults.body_height = 0.285;
  CommandFilter filter({}, defaults, [this](std::string_view line) { log_.emplace_back(line); });
  GaitRequest g = trot();
  g.step_period = g.duty_factor = g.body_height = 0.0;
  ASSERT_TRUE(filter.on_gait(g, 7));
  const CommandSnapshot& s = filter.snapshot();
  EXPECT_EQ(s.gait.step_period, 0.45);
  EXPECT_EQ(s.gait.duty_factor, 0.55);
  EXPECT_EQ(s.gait.step_height, 0.1);  // sent explicitly
  EXPECT_EQ(s.gait.body_height, 0.285);
  g.step_height = 0.0;
  ASSERT_TRUE(filter.on_gait(g, 8));
  EXPECT_EQ(filter.snapshot().gait.step_height, 0.07);
  EXPECT_TRUE(log_.empty());
}

TEST_F(CommandFilterTest, EachBadGaitFieldIsRejectedAndNamed) {
  struct Case {
    const char* field;
    void (*spoil)(GaitRequest&);
  };
  const Case cases[] = {
      {"mode", [](GaitRequest& g) { g.mode = 6; }},
      {"gait", [](GaitRequest& g) { g.gait = 200; }},
      {"step_period", [](GaitRequest& g) { g.step_period = 0.1; }},
      {"step_period", [](GaitRequest& g) { g.step_period = kNaN; }},
      {"duty_factor", [](GaitRequest& g) { g.duty_factor = 1.5; }},
      {"step_height", [](GaitRequest& g) { g.step_height = -0.01; }},
      {"step_height", [](GaitRequest& g) { g.step_height = kInf; }},
      {"body_height", [](GaitRequest& g) { g.body_height = 0.5; }},
      {"velocity.linear.x", [](GaitRequest& g) { g.velocity.linear[0] = 5.0; }},
      {"velocity.angular.y", [](GaitRequest& g) { g.velocity.angular[1] = kNaN; }},
  };
  CommandFilter filter = make();
  ASSERT_TRUE(filter.on_gait(trot(), 1));
  std::uint32_t expected_rejections = 0;
  for (const Case& c : cases) {
    GaitRequest g = trot();
    g.mode = 3;  // would change the mode if it got through
    c.spoil(g);
    EXPECT_FALSE(filter.on_gait(g, 2)) << c.field;
    EXPECT_EQ(filter.rejected(), ++expected_rejections);
    EXPECT_NE(filter.last_rejection().find(std::string("gait_cmd: ") + c.field), std::string::npos)
        << filter.last_rejection();
  }
  EXPECT_EQ(log_.size(), std::size(cases));
  EXPECT_EQ(filter.snapshot().gait.mode, Mode::kLocomote);
  EXPECT_EQ(filter.snapshot().velocity_stamp_ns, 1);
}

TEST_F(CommandFilterTest, EStopLatchesUntilClearedAndDropsTheVelocity) {
  CommandFilter filter = make();
  ASSERT_TRUE(filter.on_velocity(twist(0.5, 0.0, 0.0), 0));
  filter.on_estop(true, 10);
  EXPECT_TRUE(filter.snapshot().estop_latched);
  EXPECT_EQ(filter.snapshot().velocity_at(10).vx, 0.0);
  // A new velocity command is accepted but does not move the robot while latched.
  ASSERT_TRUE(filter.on_velocity(twist(0.5, 0.0, 0.0), 20));
  EXPECT_EQ(filter.snapshot().velocity_at(20).vx, 0.0);
  filter.on_estop(true, 30);  // engaging twice changes nothing
  EXPECT_TRUE(filter.snapshot().estop_latched);
  filter.on_estop(false, 40);
  EXPECT_FALSE(filter.snapshot().estop_latched);
  // Clearing never resumes the command sent before or during the e-stop.
  EXPECT_FALSE(filter.snapshot().has_velocity);
  EXPECT_EQ(filter.snapshot().velocity_at(40).vx, 0.0);
  EXPECT_EQ(filter.rejected(), 0u);
}

TEST_F(CommandFilterTest, InconsistentLimitsAreRefused) {
  CommandLimits swapped;
  swapped.min_step_period = 2.0;
  EXPECT_THROW(make(swapped), std::invalid_argument);
  CommandLimits nan_speed;
  nan_speed.max_forward_speed = kNaN;
  EXPECT_THROW(make(nan_speed), std::invalid_argument);
  CommandLimits no_timeout;
  no_timeout.velocity_timeout_s = 0.0;
  EXPECT_THROW(make(no_timeout), std::invalid_argument);
  GaitParameters too_low;
  too_low.body_height = 0.05;
  EXPECT_THROW(CommandFilter(CommandLimits{}, too_low), std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::dds

namespace quadmpc::dds {
namespace {

TEST_F(CommandFilterTest, AFloodOfBadCommandsIsCountedButLoggedTenLinesASecond) {
  CommandFilter filter = make();
  ASSERT_TRUE(filter.on_velocity(twist(0.2, 0.0, 0.0), 0));
  // 10 kHz of NaN for one second.
  for (int i = 0; i < 10'000; ++i) filter.on_velocity(twist(kNaN, 0.0, 0.0), 100'000LL * i);
  EXPECT_EQ(filter.rejected(), 10'000u);
  EXPECT_EQ(log_.size(), 10u);
  EXPECT_EQ(filter.snapshot().velocity.vx, 0.2);  // still the last good command
  // The next second's first line says how many were left out.
  filter.on_velocity(twist(kNaN, 0.0, 0.0), 1'500'000'000LL);
  ASSERT_EQ(log_.size(), 11u);
  EXPECT_NE(log_.back().find("9990 not logged"), std::string::npos) << log_.back();
  EXPECT_NE(log_.back().find("10001 rejected so far"), std::string::npos) << log_.back();
}

TEST(LogRateLimiter, AllowsABurstPerWindowAndReportsWhatItHeldBack) {
  LogRateLimiter limit(2, 1000);
  std::uint64_t held = 0;
  EXPECT_TRUE(limit.allow(0, held));
  EXPECT_TRUE(limit.allow(1, held));
  EXPECT_FALSE(limit.allow(2, held));
  EXPECT_FALSE(limit.allow(999, held));
  EXPECT_TRUE(limit.allow(1000, held));
  EXPECT_EQ(held, 2u);
  EXPECT_TRUE(limit.allow(1001, held));
  EXPECT_EQ(held, 0u);
}

}  // namespace
}  // namespace quadmpc::dds
