// The config file edited while quadmpcd drives the robot (issue 18, host faults), as real
// processes: the daemon goes on with the configuration it validated at start and warns once
// that the file differs, so that nobody believes the edit took effect.
#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

class DaemonWithSimConfigEdit : public quadmpc::test::DaemonSimSession {
 protected:
  DaemonWithSimConfigEdit() : DaemonSimSession("q12", "0.5") {}
};

TEST_F(DaemonWithSimConfigEdit, AnEditedConfigIsReportedAndNotApplied) {
  auto sim = startSim();
  ASSERT_TRUE(waitFor([&] { return have_truth_; }, 30s)) << sim->output();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  {
    std::ofstream edit(config(), std::ios::app);
    edit << "# edited while the daemon runs\n";
  }
  const auto stand = record(3s, kModeStand);
  ASSERT_FALSE(left_mode_) << "mode " << int{mode_} << ": " << reasons_ << logs(*sim, *daemon);
  const std::string log = daemon->output();
  const auto at = log.find("config: ");
  std::printf("config edited: %s\n", at == std::string::npos
                                         ? "not reported"
                                         : log.substr(at, log.find('\n', at) - at).c_str());
  EXPECT_NE(log.find(config() + " changed after start-up"), std::string::npos) << log;
  EXPECT_GT(means(stand).z_min, 0.9 * standing_height_);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

}  // namespace
