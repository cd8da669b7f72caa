// A full disk under quadmpcd --record (issue 18, host faults), as real processes: the recording
// directory's files point at /dev/full, which refuses every write with ENOSPC. The daemon logs
// once which file failed and why, stops recording, and the robot stands on as if nothing
// happened.
#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

class DaemonWithSimFullDisk : public quadmpc::test::DaemonSimSession {
 protected:
  DaemonWithSimFullDisk() : DaemonSimSession("q12", "0.5") {}
};

TEST_F(DaemonWithSimFullDisk, AFullDiskStopsTheRecordingNotTheRobot) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const auto telemetry = dir_ / "telemetry";  // where startDaemon() records
  std::filesystem::create_directories(telemetry);
  std::filesystem::create_symlink("/dev/full", telemetry / "control.csv");
  std::filesystem::create_symlink("/dev/full", telemetry / "solves.csv");
  auto sim = startSim();
  ASSERT_TRUE(waitFor([&] { return have_truth_; }, 30s)) << sim->output();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  const auto stand = record(4s, kModeStand);
  ASSERT_FALSE(left_mode_) << "mode " << int{mode_} << ": " << reasons_ << logs(*sim, *daemon);
  const auto s = means(stand);
  const std::string log = daemon->output();
  const auto at = log.find("recording stopped: ");
  std::printf(
      "full disk: %s; standing at %.3f..%.3f m\n",
      at == std::string::npos ? "not reported" : log.substr(at, log.find('\n', at) - at).c_str(),
      s.z_min, s.z_max);
  EXPECT_NE(at, std::string::npos) << log;
  EXPECT_NE(log.find("control.csv: No space left on device"), std::string::npos) << log;
  EXPECT_EQ(log.find("recording stopped: ", at + 1), std::string::npos) << "logged more than once";
  EXPECT_GT(s.z_min, 0.9 * standing_height_);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

}  // namespace
