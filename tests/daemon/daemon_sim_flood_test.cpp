// quadmpcd under a command flood, as a process with quadmpc-sim: 10 kHz of rt/cmd_vel with NaN
// and of out-of-range gait commands for 3 s while the MPC holds the stand. Every bad command is
// refused (the robot keeps standing), the log stays short (10 rejection lines a second at most),
// and the control loop's lateness during the flood is measured from rt/quadmpc/status.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "daemon_sim_session.hpp"
#include "quadmpc/dds/conversions.hpp"
#include "quadmpc/dds/writer.hpp"

namespace {

using namespace std::chrono_literals;
namespace dds = quadmpc::dds;

class DaemonUnderFlood : public quadmpc::test::DaemonSimSession {};

std::size_t countLines(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST_F(DaemonUnderFlood, TenKilohertzOfBadCommandsChangeNothingAndBarelyReachTheLog) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  if (HasFatalFailure()) return;

  dds::Topic<dds::msg::Twist> twist_topic(*participant_, dds::topics::kCmdVel);
  dds::Writer<dds::msg::Twist> twist(*participant_, twist_topic, dds::Qos::command());
  dds::Topic<dds::msg::GaitCommand> gait_topic(*participant_, dds::topics::kGaitCommand);
  dds::Writer<dds::msg::GaitCommand> gait(*participant_, gait_topic, dds::Qos::command());
  ASSERT_TRUE(twist.wait_for_readers(1, 10s));
  ASSERT_TRUE(gait.wait_for_readers(1, 10s));
  dds::msg::Twist nan_twist{};
  nan_twist.linear.x = std::numeric_limits<double>::quiet_NaN();
  // Out of range: a walk at 50 m/s.
  dds::msg::GaitCommand wild = dds::to_gait_command(
      {dds::Mode::kLocomote, dds::Gait::kTrot, 0.0, 0.0, 0.0, 0.0}, {50.0, 0.0, 0.0});
  wild.header.frame_id = dds::borrow("");

  const std::size_t log_before = daemon->output().size();
  double worst_lateness = 0.0;
  std::uint32_t rejected = 0;
  long sent = 0;
  const auto end = std::chrono::steady_clock::now() + 3s;
  auto next = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < end) {
    // 10 kHz of each, in bursts of 10 per millisecond.
    for (int i = 0; i < 10; ++i) {
      (void)twist.write(nan_twist);
      (void)gait.write(wild);
      sent += 2;
    }
    next += 1ms;
    std::this_thread::sleep_until(next);
    while (status_reader_->take(status_).value()) {
      worst_lateness = std::max(worst_lateness, static_cast<double>(status_->loop_lateness_max));
      rejected = status_->commands_rejected;
      mode_ = status_->mode;
    }
  }
  waitFor([] { return false; }, 1s);  // let the last samples and status arrive
  while (status_reader_->take(status_).value()) rejected = status_->commands_rejected;
  const std::string flood_log = daemon->output().substr(log_before);
  const std::size_t lines = countLines(flood_log, "] rejected ");  // one per log line
  std::printf(
      "flood: %ld commands sent in 3 s, %u rejected by the daemon, %zu rejection lines logged, "
      "worst control-loop lateness %.3f ms, mode %d\n",
      sent, rejected, lines, worst_lateness * 1e3, static_cast<int>(mode_));
  EXPECT_EQ(mode_, kModeStand) << "the flood moved the robot\n" << logs(*sim, *daemon);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
  EXPECT_GT(rejected, 1000u) << "the daemon saw hardly any of the flood";
  // 10 lines a second (the rate limit), over the 3 s and the second after.
  EXPECT_LE(lines, 50u) << "the flood flooded the log:\n" << flood_log.substr(0, 4000);
}

}  // namespace
