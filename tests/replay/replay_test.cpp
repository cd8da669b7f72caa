// Replays recorded CAN traffic (tests/replay/fixtures/<name>/, recorded from quadmpc-sim and
// quadmpcd by tools/replay/record-fixture) into `quadmpcd --replay` and compares what the
// daemon decoded, estimated and decided with the fixture's expect.yaml.
//
// The transport comes from QUADMPC_REPLAY_TRANSPORT:
//   udp  (default) the daemon's buses are udp://127.0.0.1:47301..47304 and
//        `quadmpc-canlog replay` plays the log: runs on any machine (label integration);
//   vcan the daemon listens on vcan0..3 and can-utils' canplayer plays the log: real SocketCAN,
//        inside the qemu VM of tests/vm (label vm).
//
// Each fixture is replayed twice over udp://, once per replay clock of the daemon:
//   log   the log carries replay clock frames (quadmpc-canlog clock) and the daemon ticks on
//         the log's time (--replay-clock log): the outcome does not depend on the playback's
//         pace, so the checks are those of the recording, whatever the host. The VM runs only
//         this one.
//   wall  the plain log, and the daemon ticks on its own clock as the log plays.
// The log's time and the daemon's clock are tied by the arming: the replay daemon arms its
// safety machine (OFF -> STAND_UP) at the first tick after every motor has answered, which is
// the log's first millisecond. Everything after the log's end is ignored (on the wall clock
// every motor then falls silent, which a listening daemon rightly calls a motor timeout; on the
// log's clock the ticks stop).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <time.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../daemon/child_process.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/dynamics/model.hpp"
#include "test_paths.hpp"

namespace {

using namespace std::chrono_literals;
using quadmpc::test::Child;
namespace fs = std::filesystem;

const char* const kBuses[] = {"FL", "FR", "RL", "RR"};
// tools/replay/record-fixture runs the daemon with this motor timeout.
constexpr double kRecordedMotorTimeoutS = 0.2;
constexpr double kMaxMotorTimeoutS = 1.0;  // safety.motor_timeout_s's range in daemon_config

enum class ReplayClock { kLog, kWall };

const char* clockName(ReplayClock c) {
  return c == ReplayClock::kLog ? "log" : "wall";
}

// For gtest's names of the cases.
[[maybe_unused]] void PrintTo(ReplayClock c, std::ostream* os) {
  *os << clockName(c) << " clock";
}

bool onVcan() {
  const char* t = std::getenv("QUADMPC_REPLAY_TRANSPORT");
  return t != nullptr && std::string(t) == "vcan";
}

// The replay daemon's bus spec for bus b.
std::string busSpec(int b) {
  return onVcan() ? "vcan" + std::to_string(b) : "udp://127.0.0.1:" + std::to_string(47301 + b);
}

double stampOf(const std::string& line) {
  return std::stod(line.substr(1, line.find(')') - 1));
}

// The fixture's four gzipped bus logs as one candump log in time order (one player for all).
fs::path mergeLogs(const fs::path& fixture, const YAML::Node& files, const fs::path& dir) {
  std::vector<std::pair<double, std::string>> lines;
  for (const char* bus : kBuses) {
    const fs::path plain = dir / (std::string(bus) + ".log");
    const std::string cmd = "gzip -dc '" + (fixture / files[bus].as<std::string>()).string() +
                            "' > '" + plain.string() + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream in(plain);
    for (std::string l; std::getline(in, l);)
      if (!l.empty() && l[0] == '(') lines.emplace_back(stampOf(l), l);
  }
  std::stable_sort(lines.begin(), lines.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  const fs::path merged = dir / "replay.log";
  std::ofstream out(merged);
  for (const auto& [t, l] : lines) out << l << '\n';
  return merged;
}

struct Row {
  double t = 0;
  int state = 0;
  double z = 0, vx = 0, vy = 0;
  std::array<double, 12> q{};
};

std::vector<Row> readControlCsv(const fs::path& path) {
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  std::map<std::string, int> col;
  {
    std::stringstream ss(header);
    std::string name;
    for (int i = 0; std::getline(ss, name, ','); ++i) col[name] = i;
  }
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::atof(cell.c_str()));
    if (v.size() < col.size()) continue;  // a row cut short by the stop
    Row r;
    r.t = v[col.at("t")];
    r.state = static_cast<int>(v[col.at("state")]);
    r.z = v[col.at("z")];
    r.vx = v[col.at("vx")];
    r.vy = v[col.at("vy")];
    for (int j = 0; j < 12; ++j) {
      char key[8];
      std::snprintf(key, sizeof key, "q%d", j);
      r.q[j] = v[col.at(key)];
    }
    rows.push_back(r);
  }
  return rows;
}

struct Transition {
  std::string from, to, reason, text;
};

// "safety: A -> B (reason): text" and "safety: A refused: text" lines of the daemon's log.
std::vector<Transition> readTransitions(const std::string& log) {
  static const std::regex moved(R"(safety: (\S+) -> (\S+) \(([^)]*)\): (.*)$)");
  static const std::regex refused(R"(safety: (\S+) refused: (.*)$)");
  std::vector<Transition> out;
  std::stringstream ss(log);
  for (std::string line; std::getline(ss, line);) {
    std::smatch m;
    if (std::regex_search(line, m, moved))
      out.push_back({m[1], m[2], m[3], m[4]});
    else if (std::regex_search(line, m, refused))
      out.push_back({m[1], m[1], "refused", m[2]});
  }
  return out;
}

const char* const kStateNames[] = {"OFF", "STAND_UP", "STAND", "LOCOMOTE", "SIT_DOWN", "DAMPING"};

// The log with replay clock frames every millisecond, as quadmpc-canlog writes it.
fs::path clockedLog(const fs::path& log) {
  fs::path out = log;
  out.replace_extension(".clocked.log");
  const std::string cmd = std::string(QUADMPC_CANLOG) + " clock '" + log.string() + "' -o '" +
                          out.string() + "' 2>/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

// The shell command that plays `log` onto the replay daemon's buses (quadmpc-canlog at `speed`
// times the recorded pace; canplayer at its own).
std::string playerCommand(const fs::path& log, double speed = 1.0) {
  std::string play;
  if (onVcan()) {
    play = "canplayer -I '" + log.string() + "'";
  } else {
    play = std::string(QUADMPC_CANLOG) + " replay '" + log.string() + "' --speed " +
           std::to_string(speed);
  }
  // Appended piecewise: GCC 12 warns (-Wrestrict, falsely) on " " + std::string inlined here.
  for (int b = 0; b < 4; ++b) {
    play += onVcan() ? " " : " --map ";
    play += busSpec(b);
    play += '=';
    play += kBuses[b];
  }
  return play;
}

// How much slower than recorded the player plays on the wall clock (measured on this project's
// VM; only the wall clock's motor timeout depends on it). quadmpc-canlog keeps the log's time.
// The VM's canplayer under TCG, with the replay daemon running on the same emulated CPU, plays
// 2 s of log in ~7 s on a quiet host (3.5) and in 12-26 s on a loaded one (6-13, with stalls of
// the whole VM). It cannot be measured before the run: played without the daemon, the same log
// goes 2-4 times faster.
double expectedPlaybackStretch(ReplayClock clock) {
  return onVcan() && clock == ReplayClock::kWall ? 5.0 : 1.0;
}

// Inside the VM only, with QUADMPC_REPLAY_REALTIME_JUMPS=1 (issue 18, host faults: "a
// CLOCK_REALTIME jump must change nothing"): while the log plays, the VM's wall clock jumps an
// hour ahead and back every 200 ms (an NTP step, an operator's `date -s`). Every limit of the
// daemon runs on CLOCK_MONOTONIC or the log's time, so the checks must pass unchanged. Setting
// the clock needs root, and it is the VM's own clock, not the host's.
class RealtimeJumps {
 public:
  RealtimeJumps() {
    const char* on = std::getenv("QUADMPC_REPLAY_REALTIME_JUMPS");
    if (!onVcan() || on == nullptr || std::string(on) != "1") return;
    thread_ = std::thread([this] {
      bool ahead = false;
      while (!done_.load()) {
        timespec now{};
        clock_gettime(CLOCK_REALTIME, &now);
        now.tv_sec += ahead ? -3600 : 3600;
        if (clock_settime(CLOCK_REALTIME, &now) != 0) {
          std::printf("realtime jumps: clock_settime failed: %s\n", std::strerror(errno));
          return;
        }
        ahead = !ahead;
        ++count_;
        std::this_thread::sleep_for(200ms);
      }
      if (ahead) {  // back to where it was
        timespec now{};
        clock_gettime(CLOCK_REALTIME, &now);
        now.tv_sec -= 3600;
        clock_settime(CLOCK_REALTIME, &now);
      }
    });
  }
  ~RealtimeJumps() { stop(); }
  void stop() {
    done_.store(true);
    if (!thread_.joinable()) return;
    thread_.join();
    std::printf("realtime jumps: the wall clock jumped %d times by an hour during the playback\n",
                count_.load());
    EXPECT_GT(count_.load(), 4) << "the clock did not jump";
  }

 private:
  std::thread thread_;
  std::atomic<bool> done_{false};
  std::atomic<int> count_{0};
};

// What one replay left behind: the daemon's log and control.csv, and how long the playing took.
struct ReplayRun {
  std::string daemon_log;
  fs::path control_csv;
  double play_s = 0.0;
};

// Plays the fixture's merged log (clocked for the log clock) into a replay daemon, whose motor
// timeout is `motor_timeout_s`, and stops the daemon after it.
void runReplay(const fs::path& log, const fs::path& dir, ReplayClock clock, double motor_timeout_s,
               double speed, ReplayRun& run) {
  // The replay runs on whatever DDS is there (nothing publishes in its domain).
  ::setenv("CYCLONEDDS_URI",
           ("file://" + quadmpc::test::source_path("config/dds/loopback.xml")).c_str(), 0);
  ::setenv("ROS_DOMAIN_ID", "11", 1);
  std::vector<std::string> argv = {QUADMPCD_PROGRAM,
                                   "--config",
                                   quadmpc::test::source_path("config/q12.yaml"),
                                   "--replay",
                                   "--replay-clock",
                                   clockName(clock),
                                   "--record",
                                   (dir / "out").string(),
                                   "--set",
                                   "safety.motor_timeout_s=" + std::to_string(motor_timeout_s)};
  for (int b = 0; b < 4; ++b) {
    argv.push_back("--bus");
    argv.push_back(std::string(kBuses[b]) + "=" + busSpec(b));
  }
  Child daemon(argv, (dir / "daemon.log").string());
  const auto ready_by = std::chrono::steady_clock::now() + 120s;
  while (daemon.output().find("] ready") == std::string::npos) {
    ASSERT_LT(std::chrono::steady_clock::now(), ready_by) << daemon.output();
    ASSERT_EQ(daemon.wait(0ms), -1) << "quadmpcd exited:\n" << daemon.output();
    std::this_thread::sleep_for(20ms);
  }
  const std::string play = playerCommand(clock == ReplayClock::kLog ? clockedLog(log) : log, speed);
  const auto play_start = std::chrono::steady_clock::now();
  RealtimeJumps jumps;
  ASSERT_EQ(std::system(play.c_str()), 0) << play;
  jumps.stop();
  run.play_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - play_start).count();
  std::this_thread::sleep_for(300ms);
  daemon.signal(SIGINT);
  ASSERT_EQ(daemon.wait(60s), 0) << daemon.output();
  run.daemon_log = daemon.output();
  run.control_csv = dir / "out" / "control.csv";
}

using ReplayCase = std::tuple<std::string, ReplayClock>;

class Replay : public ::testing::TestWithParam<ReplayCase> {};

TEST_P(Replay, DecodesEstimatesAndReactsAsExpected) {
  const std::string name = std::get<0>(GetParam());
  const ReplayClock clock = std::get<1>(GetParam());
  const fs::path fixture = quadmpc::test::source_path("tests/replay/fixtures/" + name);
  const YAML::Node expect = YAML::LoadFile((fixture / "expect.yaml").string());
  const fs::path dir =
      fs::temp_directory_path() /
      ("quadmpc-replay-" + name + "-" + clockName(clock) + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log = mergeLogs(fixture, expect["log_files"], dir);
  const double duration = expect["window_s"][1].as<double>() - expect["window_s"][0].as<double>();

  // The recording ran with a 0.2 s motor timeout. On the log's clock that is the timeout. On
  // the wall clock a stretched playback (the VM's canplayer) stretches the gaps between frames,
  // and the host's stalls with them: the timeout is 0.2 s of log at the expected pace, within
  // the daemon's range (1 s at most). That is still shorter than the 0.8 s of log that the
  // motor-timeout fixture's motor stays silent for, at any pace from 1.25 on.
  const double motor_timeout_s =
      std::min(kMaxMotorTimeoutS, kRecordedMotorTimeoutS * expectedPlaybackStretch(clock));
  ReplayRun run;
  runReplay(log, dir, clock, motor_timeout_s, 1.0, run);
  if (HasFatalFailure()) return;
  const double play_s = run.play_s;
  std::printf(
      "%s (%s clock): %.2f s of log played in %.2f s (stretch %.2f; motor timeout %.3f s)\n",
      name.c_str(), clockName(clock), duration, play_s, play_s / duration, motor_timeout_s);

  // The arming tick is the log's start.
  const std::vector<Row> all = readControlCsv(run.control_csv);
  const auto armed = std::find_if(all.begin(), all.end(), [](const Row& r) { return r.state; });
  ASSERT_NE(armed, all.end()) << "the replay daemon never armed:\n" << run.daemon_log;
  const double t0 = armed->t;
  // The log ends with the last reply, which is the last change of a joint (at the latest when
  // the player ended: the VM may stretch the playback). Later rows only hold the last values.
  double log_end = 0.0;
  for (auto it = armed + 1; it != all.end() && it->t - t0 <= std::max(duration, play_s); ++it)
    if (it->q != (it - 1)->q) log_end = it->t - t0;
  std::printf("%s: log end at %.3f s of the daemon's clock after arming\n", name.c_str(), log_end);
  std::vector<Row> rows;
  for (auto it = armed; it != all.end() && it->t - t0 <= log_end; ++it) rows.push_back(*it);
  ASSERT_GT(rows.size(), 100u);

  // Joints, against the log's feedback as transport/can's LogDecoder reads it.
  {
    const auto config_loaded =
        quadmpc::daemon::loadDaemonConfig(quadmpc::test::source_path("config/q12.yaml"), {}, {});
    const auto model = quadmpc::daemon::buildRobotModel(config_loaded);
    const YAML::Node joints = expect["joints"];
    const double tol = joints["tolerance"].as<double>();
    // First and last reply, extremes: none depends on the playback's pace, which the VM
    // stretches unevenly (a mean over ticks would).
    for (int j = 0; j < 12; ++j) {
      const std::string& joint = model.joint_names[j];
      const YAML::Node e = joints["per_joint"][joint];
      ASSERT_TRUE(e) << joint << " missing in expect.yaml";
      double lo = 1e9, hi = -1e9;
      for (const Row& r : rows) {
        lo = std::min(lo, r.q[j]);
        hi = std::max(hi, r.q[j]);
      }
      EXPECT_NEAR(rows.front().q[j], e["first"].as<double>(), tol) << joint << " first";
      EXPECT_NEAR(rows.back().q[j], e["last"].as<double>(), tol) << joint << " last";
      EXPECT_NEAR(lo, e["min"].as<double>(), tol) << joint << " min";
      EXPECT_NEAR(hi, e["max"].as<double>(), tol) << joint << " max";
    }
  }

  // The estimator, against the simulator's ground truth.
  {
    const YAML::Node est = expect["estimator"];
    // The window is in seconds of log. The VM's canplayer plays the log 5-16 times slower
    // than it was recorded, so the window is stretched by the pace this playback had (the log's
    // end on the daemon's clock over its length); unstretched, it would cover only the first
    // fraction of a second, while the estimator still converges from rest.
    const double pace = std::max(1.0, log_end / duration);
    const double from = est["from_s"].as<double>() * pace;
    const double until = est["until_s"].as<double>() * pace;
    double n = 0, z = 0, vx = 0, vy = 0;
    for (const Row& r : rows) {
      if (r.t - t0 < from || r.t - t0 >= until) continue;
      ++n;
      z += r.z;
      vx += r.vx;
      vy += r.vy;
    }
    ASSERT_GT(n, 50) << "estimator window";
    std::printf("%s: estimate z %.4f vx %.4f vy %.4f (truth %.4f %.4f %.4f)\n", name.c_str(), z / n,
                vx / n, vy / n, est["z"]["mean"].as<double>(), est["vx"]["mean"].as<double>(),
                est["vy"]["mean"].as<double>());
    EXPECT_NEAR(z / n, est["z"]["mean"].as<double>(), est["z"]["tolerance"].as<double>()) << "z";
    EXPECT_NEAR(vx / n, est["vx"]["mean"].as<double>(), est["vx"]["tolerance"].as<double>())
        << "vx";
    EXPECT_NEAR(vy / n, est["vy"]["mean"].as<double>(), est["vy"]["tolerance"].as<double>())
        << "vy";
  }

  // Safety: the transitions within the log, in order, with their reasons and times. Each state
  // change in control.csv is one transition line of the log (refusals change nothing).
  {
    std::vector<double> change_times;
    int state = 0;
    for (const Row& r : all) {
      if (r.state != state) change_times.push_back(r.t - t0);
      state = r.state;
    }
    std::vector<Transition> got;
    std::vector<double> got_times;
    std::size_t k = 0;
    for (const Transition& tr : readTransitions(run.daemon_log)) {
      const bool refused = tr.reason == "refused";
      const double t = refused ? -1.0 : (k < change_times.size() ? change_times[k] : 1e9);
      if (!refused) ++k;
      if (t > log_end + 0.05) break;
      got.push_back(tr);
      got_times.push_back(t);
    }
    const YAML::Node want = expect["safety"]["transitions"];
    ASSERT_EQ(got.size(), want.size()) << run.daemon_log;
    for (std::size_t i = 0; i < got.size(); ++i) {
      const YAML::Node w = want[i];
      EXPECT_EQ(got[i].from, w["from"].as<std::string>()) << i;
      EXPECT_EQ(got[i].to, w["to"].as<std::string>()) << i;
      EXPECT_EQ(got[i].reason, w["reason"].as<std::string>()) << i;
      EXPECT_NE(got[i].text.find(w["text"].as<std::string>()), std::string::npos)
          << i << ": '" << got[i].text << "'";
      if (got_times[i] < 0.0) continue;  // a refusal: no state change to time it by
      const double at = w["at"].as<double>();
      if (clock == ReplayClock::kLog) {
        // The log's time: where the recording reacted, to the tick (and a tick of rounding).
        EXPECT_NEAR(got_times[i], at, 0.0025) << i << " " << got[i].text;
      } else {
        // Late by the playback's stretching at most; never early.
        const double slack = 0.1 + std::max(0.0, play_s - duration);
        EXPECT_GE(got_times[i], at - 0.05) << i << " " << got[i].text;
        EXPECT_LE(got_times[i], at + slack) << i << " " << got[i].text;
      }
      std::printf("%s: %s -> %s (%s): %s at %.3f s (expected %.3f s)\n", name.c_str(),
                  got[i].from.c_str(), got[i].to.c_str(), got[i].reason.c_str(),
                  got[i].text.c_str(), got_times[i], at);
    }
    EXPECT_EQ(kStateNames[rows.back().state], expect["safety"]["final_state"].as<std::string>());
  }
  if (!HasFailure()) fs::remove_all(dir);
}

std::string caseName(const ::testing::TestParamInfo<ReplayCase>& c) {
  std::string name = std::get<0>(c.param) + "_" + clockName(std::get<1>(c.param)) + "_clock";
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name;
}

// Every directory of tests/replay/fixtures with an expect.yaml, in name order: a new fixture
// is tested without touching this file. The directory comes from the build, not from
// QUADMPC_SOURCE_DIR: ctest lists the tests by running this binary without its test
// environment.
std::vector<std::string> fixtureNames() {
  std::vector<std::string> names;
  const fs::path root = QUADMPC_REPLAY_FIXTURES;
  for (const auto& entry : fs::directory_iterator(root))
    if (fs::exists(entry.path() / "expect.yaml")) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// The VM replays on the log's clock only: its canplayer plays 5-20 times slower than recorded,
// which the wall clock can only be given slack for.
std::vector<ReplayCase> replayCases() {
  std::vector<ReplayCase> cases;
  for (const std::string& name : fixtureNames()) {
    cases.emplace_back(name, ReplayClock::kLog);
    if (!onVcan()) cases.emplace_back(name, ReplayClock::kWall);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, Replay, ::testing::ValuesIn(replayCases()), caseName);

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// On the log's clock the daemon's every decision is a function of the log alone: played 2.5
// times faster and 2.5 times slower than recorded, the motor-timeout fixture gives the same
// control.csv, byte for byte (every estimate, joint and state of every tick, each stamped with
// the log's time), and the same transitions. On the wall clock the fast playback would not even
// find the motor timeout at the same place.
TEST(ReplayOnTheLogClock, TheOutcomeDoesNotDependOnThePlaybackPace) {
  if (onVcan()) GTEST_SKIP() << "canplayer plays at one pace; the udp:// run compares two";
  const std::string name = "motor-timeout";
  const fs::path fixture = quadmpc::test::source_path("tests/replay/fixtures/" + name);
  const YAML::Node expect = YAML::LoadFile((fixture / "expect.yaml").string());
  std::vector<std::string> csv, transitions;
  for (const double speed : {2.5, 0.4}) {
    const fs::path dir =
        fs::temp_directory_path() /
        ("quadmpc-replay-pace-" + std::to_string(speed) + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path log = mergeLogs(fixture, expect["log_files"], dir);
    ReplayRun run;
    runReplay(log, dir, ReplayClock::kLog, kRecordedMotorTimeoutS, speed, run);
    if (HasFatalFailure()) return;
    std::printf("speed %.1f: played in %.2f s\n", speed, run.play_s);
    csv.push_back(readFile(run.control_csv));
    std::string lines;
    for (const Transition& tr : readTransitions(run.daemon_log))
      lines += tr.from + " -> " + tr.to + " (" + tr.reason + "): " + tr.text + "\n";
    transitions.push_back(lines);
    fs::remove_all(dir);
  }
  ASSERT_GT(std::count(csv[0].begin(), csv[0].end(), '\n'), 1700) << "1.8 s of log at 1 kHz";
  EXPECT_TRUE(csv[0] == csv[1]) << "control.csv differs between the paces";
  EXPECT_EQ(transitions[0], transitions[1]);
  EXPECT_NE(transitions[0].find("STAND_UP -> DAMPING (motor timeout)"), std::string::npos)
      << transitions[0];
}

// The six recorded so far are all there (a fixture lost from the tree would otherwise go
// unnoticed: the list above is what is found).
TEST(ReplayFixtures, TheRecordedFixturesAreFound) {
  const std::vector<std::string> names = fixtureNames();
  for (const char* name :
       {"frame-loss", "motor-error", "motor-reboot", "motor-timeout", "over-temperature", "trot"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
}

}  // namespace
