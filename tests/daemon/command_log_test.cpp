// CommandLog: a 10 Hz stream of the same command is one line; changes of mode, gait or e-stop
// are logged at once; velocity changes at most once a second, the newest, and never lost.
#include "quadmpc/daemon/command_log.hpp"

#include <gtest/gtest.h>

#include <string>

namespace quadmpc::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

dds::CommandSnapshot walk(double vx, dds::Gait gait = dds::Gait::kTrot) {
  dds::CommandSnapshot c;
  c.gait.mode = dds::Mode::kLocomote;
  c.gait.gait = gait;
  c.velocity.vx = vx;
  return c;
}

TEST(CommandLog, AStreamOfTheSameCommandIsOneLineAndItsRepeatsAreCounted) {
  CommandLog log;
  const auto first = log.accepted(walk(0.4), 0);
  ASSERT_TRUE(first);
  EXPECT_EQ(*first, "command: mode locomote gait trot v (0.40, 0.00, 0.00) e-stop clear");
  for (int i = 1; i <= 150; ++i) {  // 15 s at 10 Hz
    EXPECT_FALSE(log.accepted(walk(0.4), i * 100 * kMs));
    EXPECT_FALSE(log.poll(i * 100 * kMs + kMs));
  }
  dds::CommandSnapshot stand_command;
  stand_command.gait.mode = dds::Mode::kStand;
  const auto stand = log.accepted(stand_command, 15'100 * kMs);
  ASSERT_TRUE(stand);
  EXPECT_NE(stand->find("mode stand"), std::string::npos) << *stand;
  EXPECT_NE(stand->find("(150 more accepted since the last line)"), std::string::npos) << *stand;
}

TEST(CommandLog, GaitAndEStopChangesAreLoggedAtOnce) {
  CommandLog log;
  ASSERT_TRUE(log.accepted(walk(0.2), 0));
  EXPECT_TRUE(log.accepted(walk(0.2, dds::Gait::kWalk), 10 * kMs));
  dds::CommandSnapshot stopped = walk(0.2, dds::Gait::kWalk);
  stopped.estop_latched = true;
  const auto estop = log.accepted(stopped, 20 * kMs);
  ASSERT_TRUE(estop);
  EXPECT_NE(estop->find("e-stop latched"), std::string::npos);
}

TEST(CommandLog, AJoystickSweepIsLoggedOnceASecondEndingOnItsLastValue) {
  CommandLog log;
  ASSERT_TRUE(log.accepted(walk(0.0), 0));
  int lines = 0;
  std::string last;
  // 0.0 -> 0.5 m/s over 2.5 s at 10 Hz, then held.
  for (int i = 1; i <= 25; ++i) {
    const std::int64_t t = i * 100 * kMs;
    if (auto l = log.accepted(walk(0.02 * i), t)) ++lines, last = *l;
    if (auto l = log.poll(t + kMs)) ++lines, last = *l;
  }
  EXPECT_EQ(lines, 2);  // at 1.0 s and 2.0 s
  // Nothing more arrives: the held-back 0.50 comes out when its second is up.
  EXPECT_FALSE(log.poll(2'600 * kMs));
  const auto final_line = log.poll(3'000 * kMs);
  ASSERT_TRUE(final_line);
  EXPECT_NE(final_line->find("v (0.50, 0.00, 0.00)"), std::string::npos) << *final_line;
  EXPECT_FALSE(log.poll(5'000 * kMs));
}

TEST(CommandLog, AVelocityThatReturnsToTheLoggedOneIsNotLoggedAgain) {
  CommandLog log;
  ASSERT_TRUE(log.accepted(walk(0.3), 0));
  EXPECT_FALSE(log.accepted(walk(0.35), 100 * kMs));
  EXPECT_FALSE(log.accepted(walk(0.3), 200 * kMs));
  EXPECT_FALSE(log.poll(2'000 * kMs));
}

}  // namespace
}  // namespace quadmpc::daemon
