// quadmpcd's command line as a process: --check on good and broken configs, --help, bad options.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "dds_test_domain.hpp"
#include "test_paths.hpp"

namespace {

using namespace std::chrono_literals;
using quadmpc::test::Child;

struct Run {
  int status;
  std::string output;
};

Run quadmpcd(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {QUADMPCD_PROGRAM};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto log = std::filesystem::temp_directory_path() /
                   ("quadmpcd-cli-" + std::to_string(::getpid()) + ".log");
  Child c(argv, log.string());
  const int status = c.wait(60s);
  return {status, c.output()};
}

TEST(QuadmpcdCli, CheckAcceptsTheShippedConfig) {
  const auto r = quadmpcd({"--config", quadmpc::test::source_path("config/q12.yaml"), "--check"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("valid (4 buses, 12 motors"), std::string::npos) << r.output;
}

TEST(QuadmpcdCli, CheckPrintsEveryErrorAndExitsOne) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("quadmpcd-cli-broken-" + std::to_string(::getpid()) + ".yaml");
  std::ifstream in(quadmpc::test::source_path("config/q12.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto edit = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  edit("urdf: robots/q12/robot.urdf",
       "urdf: " + quadmpc::test::source_path("config/robots/q12/robot.urdf"));
  edit("  max_tilt_rad: 0.8 ", "  max_tilt_rad: .nan ");
  edit("  status_rate_hz: 20 ", "  status_rate_hz: -1 ");
  std::ofstream(path) << text;
  const auto r = quadmpcd({"--config", path.string(), "--check"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("2 error(s)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(path.string() + ": safety.max_tilt_rad: nan is not a finite number"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find(path.string() + ": telemetry.status_rate_hz: -1 is outside"),
            std::string::npos)
      << r.output;
}

TEST(QuadmpcdCli, CheckAppliesBusOverridesAndSettings) {
  const auto config = quadmpc::test::source_path("config/q12.yaml");
  EXPECT_EQ(quadmpcd({"--config", config, "--check", "--bus", "FL=udp://127.0.0.1:47001"}).status,
            0);
  const auto r =
      quadmpcd({"--config", config, "--check", "--bus", "XX=vcan0", "--set", "safety.pd_kp=900"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("no bus named 'XX'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("safety.pd_kp: 900 at joint"), std::string::npos) << r.output;
}

TEST(QuadmpcdCli, SaysWhenSchedulingIsNotAppliedAndStopsCleanlyOnSigterm) {
  // CPU 1000 does not exist, so pinning the control thread fails whatever the privileges.
  const int base = 45000 + static_cast<int>(::getpid() % 500) * 4;
  std::vector<std::string> argv = {
      QUADMPCD_PROGRAM,
      "--config",
      quadmpc::test::source_path("config/q12.yaml"),
      "--set",
      "threads.control.cpu=1000",
      "--set",
      "telemetry.dds_domain=" + std::to_string(quadmpc::test::lockFreeDomain())};
  int port = base;
  for (const char* bus : {"FL", "FR", "RL", "RR"}) {
    argv.push_back("--bus");
    argv.push_back(std::string(bus) + "=udp://127.0.0.1:" + std::to_string(port++));
  }
  const auto log = std::filesystem::temp_directory_path() /
                   ("quadmpcd-cli-run-" + std::to_string(::getpid()) + ".log");
  Child daemon(argv, log.string());
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (daemon.output().find("] ready") == std::string::npos &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(20ms);
  std::this_thread::sleep_for(300ms);
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(30s), 0) << daemon.output();
  const auto out = daemon.output();
  EXPECT_NE(out.find("control thread runs without real-time scheduling: CPU affinity 1000:"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("solver thread: box-fddp, 50 knots x 0.01 s"), std::string::npos) << out;
  EXPECT_NE(out.find("motors disabled"), std::string::npos) << out;
}

TEST(QuadmpcdCli, HelpNamesEveryOptionAndBadOptionsExitTwo) {
  const auto help = quadmpcd({"--help"});
  EXPECT_EQ(help.status, 0);
  for (const char* option :
       {"--config", "--check", "--log-level", "--bus", "--set", "--record", "--replay-clock"})
    EXPECT_NE(help.output.find(option), std::string::npos) << option << "\n" << help.output;
  EXPECT_EQ(quadmpcd({"--frobnicate"}).status, 2);
  EXPECT_EQ(quadmpcd({"--check"}).status, 2);  // no --config
  EXPECT_EQ(quadmpcd({"--config"}).status, 2);
  EXPECT_EQ(quadmpcd({"--config", "x.yaml", "--log-level", "loud"}).status, 2);
  const auto clock = quadmpcd({"--config", "x.yaml", "--replay", "--replay-clock", "mine"});
  EXPECT_EQ(clock.status, 2);
  EXPECT_NE(clock.output.find("--replay-clock is wall or log, not 'mine'"), std::string::npos)
      << clock.output;
  const auto alone = quadmpcd({"--config", "x.yaml", "--replay-clock", "log"});
  EXPECT_EQ(alone.status, 2);
  EXPECT_NE(alone.output.find("--replay-clock is for --replay only"), std::string::npos)
      << alone.output;
}

}  // namespace
