// The process soak (label soak, outside the default run: tools/soak): quadmpcd and quadmpc-sim
// as real processes for 15 minutes (QUADMPC_PROCESS_SOAK_S), a minute's script over and over
// with quadmpc-ctl: trot, trot and turn, walk, stand. Measured: the daemon's resident memory
// every minute (flat), its log's growth (bounded: nothing repeats every tick), the telemetry,
// solve and log queues (no record dropped), the loop's overruns, and the CAN frames each end
// counted (the daemon's sent against the simulator's received, and back).
#include <map>
#include <regex>

#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

double soakSeconds() {
  const char* s = std::getenv("QUADMPC_PROCESS_SOAK_S");
  return s != nullptr ? std::max(60.0, std::atof(s)) : 900.0;
}

long residentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// "bus FL: N frames sent, M received" (quadmpcd) and "bus FL: N frames in, M replies sent"
// (quadmpc-sim), by bus.
std::map<std::string, std::pair<unsigned long long, unsigned long long>> busTotals(
    const std::string& log, const std::regex& pattern) {
  std::map<std::string, std::pair<unsigned long long, unsigned long long>> totals;
  for (std::sregex_iterator it(log.begin(), log.end(), pattern), end; it != end; ++it)
    totals[(*it)[1]] = {std::stoull((*it)[2]), std::stoull((*it)[3])};
  return totals;
}

class DaemonWithSimSoak : public quadmpc::test::DaemonSimSession {
 protected:
  DaemonWithSimSoak() : DaemonSimSession("q12", "0.5") {}
};

TEST_F(DaemonWithSimSoak, FifteenMinutesOfGaitsWithFlatMemoryBoundedLogsAndEveryFrameCounted) {
  const double duration = soakSeconds();
  sim_duration_s_ = static_cast<int>(duration) + 120;
  auto sim = startSim();
  ASSERT_TRUE(waitFor([&] { return have_truth_; }, 30s)) << sim->output();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);

  std::vector<long> rss;
  std::vector<std::size_t> log_lines;
  double z_min = 1e9;
  bool left = false;
  std::string left_why;
  const auto start = std::chrono::steady_clock::now();
  int minute = 0;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() + 60.0 <=
         duration + 1e-6) {
    rss.push_back(residentKb(daemon->pid()));
    log_lines.push_back(lines(daemon->output()));
    std::printf("minute %2d: resident %ld kB, %zu log lines\n", minute, rss.back(),
                log_lines.back());
    std::fflush(stdout);
    // 20 s trot, 15 s trot and turn, 15 s walk, 10 s stand.
    const std::vector<std::pair<std::vector<std::string>, int>> script = {
        {{"--gait", "trot", "--vx", "0.4", "--duration", "20"}, 20},
        {{"--gait", "trot", "--vx", "0.25", "--yaw", "0.5", "--duration", "15"}, 15},
        {{"--gait", "walk", "--vx", "0.2", "--duration", "15"}, 15}};
    // Each part: its command in force first (the previous walker's lease passes when it
    // leaves), then recorded in its mode until it ends.
    const auto part = [&](std::uint8_t mode, int seconds) {
      if (!waitFor([&] { return mode_ == mode; }, 5s)) {
        left = true;
        left_why = "mode " + std::to_string(mode_) + " instead of " + std::to_string(mode) + ": " +
                   reasons_;
        return;
      }
      const auto samples = record(std::chrono::seconds(seconds), mode);
      for (const auto& s : samples) z_min = std::min(z_min, s.z);
      if (left_mode_ && (mode_ == kModeDamping || mode_ == kModeFault)) {
        left = true;
        left_why = reasons_;
      }
    };
    for (const auto& [args, seconds] : script) {
      auto walker = walk(args);
      part(kModeLocomote, seconds - 1);
      walker->wait(std::chrono::seconds(10));
    }
    EXPECT_EQ(ctl({"stand"}), 0);
    part(kModeStand, 9);
    if (left) break;
    ++minute;
  }
  rss.push_back(residentKb(daemon->pid()));
  log_lines.push_back(lines(daemon->output()));
  daemon->signal(SIGTERM);
  ASSERT_EQ(daemon->wait(30s), 0) << logs(*sim, *daemon);
  sim->signal(SIGTERM);
  ASSERT_EQ(sim->wait(30s), 0) << sim->output();

  const std::string dlog = daemon->output(), slog = sim->output();
  const auto sent = busTotals(dlog, std::regex(R"(bus (\w+): (\d+) frames sent, (\d+) received)"));
  const auto seen =
      busTotals(slog, std::regex(R"(bus (\w+): (\d+) frames in, (\d+) replies sent)"));
  std::printf(
      "%d minutes; resident %ld kB after the first, %ld kB at the end; log %zu lines "
      "after the first minute, %zu at the end; trunk >= %.3f m\n",
      minute, rss.size() > 1 ? rss[1] : rss[0], rss.back(),
      log_lines.size() > 1 ? log_lines[1] : log_lines[0], log_lines.back(), z_min);
  EXPECT_FALSE(left) << "damped: " << left_why << logs(*sim, *daemon);
  EXPECT_GT(z_min, 0.5 * standing_height_);
  ASSERT_EQ(sent.size(), 4u) << dlog;
  ASSERT_EQ(seen.size(), 4u) << slog;
  for (const auto& [bus, counts] : sent) {
    const auto& other = seen.at(bus);
    std::printf(
        "bus %s: daemon sent %llu, simulator took %llu; simulator sent %llu, daemon took "
        "%llu\n",
        bus.c_str(), counts.first, other.first, other.second, counts.second);
    // Loopback UDP may lose a datagram now and then under load; more than 1 in 10^4 is a leak.
    EXPECT_LE(counts.first - std::min(counts.first, other.first), counts.first / 10000) << bus;
    EXPECT_LE(other.second - std::min(other.second, counts.second), other.second / 10000) << bus;
  }
  EXPECT_EQ(dlog.find("records dropped"), std::string::npos) << "telemetry or solve ring";
  EXPECT_EQ(dlog.find("messages dropped while its queue was full"), std::string::npos);
  if (rss.size() > 2) {
    // Locked and preallocated: flat to within 1 MB after the first minute.
    EXPECT_LT(rss.back() - rss[1], 1024) << "kB";
    // The log grows with the commands (a few lines each), not with time.
    const double per_minute =
        static_cast<double>(log_lines.back() - log_lines[1]) / static_cast<double>(rss.size() - 2);
    std::printf("log: %.1f lines a minute after the first\n", per_minute);
    EXPECT_LT(per_minute, 60.0);
  }
}

}  // namespace
