// The daemon's process stopped and continued (SIGSTOP, SIGCONT: a debugger, a hung host, an
// operator's ctrl-Z; issue 18, host faults), as real processes. A stop shorter than every age
// limit is ridden through on the drivers' hold gains, like the VM's blackouts. After a stop of
// a second the drivers have disabled themselves (their own CAN timeout, 0.3 s here) and the
// plan is far older than its limit: the daemon must not drive the robot again with it, but damp
// and say why.
#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

class DaemonWithSimStopped : public quadmpc::test::DaemonSimSession {
 protected:
  DaemonWithSimStopped() : DaemonSimSession("q12", "0.5") {}
};

TEST_F(DaemonWithSimStopped, ABriefStopIsRiddenThroughALongOneDamps) {
  auto sim = startSim();
  ASSERT_TRUE(waitFor([&] { return have_truth_; }, 30s)) << sim->output();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  record(2s, kModeStand);

  // 50 ms: with this VM's own stalls (up to ~130 ms) still below the session's 0.2 s motor
  // timeout.
  daemon->signal(SIGSTOP);
  std::this_thread::sleep_for(50ms);
  daemon->signal(SIGCONT);
  const auto after_brief = record(3s, kModeStand);
  ASSERT_FALSE(left_mode_) << "a 50 ms stop left STAND: mode " << int{mode_} << ": " << reasons_
                           << logs(*sim, *daemon);
  const auto brief = means(after_brief);
  std::printf("stopped 50 ms: stood on at %.3f..%.3f m\n", brief.z_min, brief.z_max);
  EXPECT_GT(brief.z_min, 0.9 * standing_height_);

  daemon->signal(SIGSTOP);
  std::this_thread::sleep_for(1000ms);
  daemon->signal(SIGCONT);
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeDamping || mode_ == kModeFault; }, 5s))
      << "mode " << int{mode_} << " after a 1 s stop" << logs(*sim, *daemon);
  const std::string log = daemon->output();
  const auto at = log.find("STAND -> ");
  std::printf("stopped 1 s: %s\n", at == std::string::npos
                                       ? "no transition logged"
                                       : log.substr(at, log.find('\n', at) - at).c_str());
  EXPECT_NE(at, std::string::npos) << log;
  // Whichever limit the first tick after the stop finds broken, it names it.
  EXPECT_TRUE(log.find("stale policy") != std::string::npos ||
              log.find("motor timeout") != std::string::npos ||
              log.find("IMU timeout") != std::string::npos)
      << log;
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

}  // namespace
