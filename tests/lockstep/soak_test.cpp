// The lockstep soak (label soak, outside the default run: tools/soak): an hour of simulated q12
// on the daemon's control and MPC path, a minute's script over and over: stand, trot, trot and
// turn, a push from the side, walk, pace, stand. Measured: the process's resident memory every
// simulated minute (it must stay flat), allocations in every control tick and every solve
// after the warm-up (none allowed), CAN frames the daemon sent that the simulator never took
// (none), and that the robot never damped or fell. QUADMPC_SOAK_S shortens it (e.g. 300).
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "alloc_counter.hpp"
#include "lockstep.hpp"
#include "lockstep_test_support.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/safety_machine.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

double soakSeconds() {
  const char* s = std::getenv("QUADMPC_SOAK_S");
  return s != nullptr ? std::max(60.0, std::atof(s)) : 3600.0;
}

double residentMb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(::sysconf(_SC_PAGESIZE)) / 1048576.0;
}

Event command(double t, dds::Mode mode, dds::Gait gait, double vx, double yaw_rate) {
  Event e = locomote(t, vx, yaw_rate);
  e.mode = mode;
  e.gait = gait;
  return e;
}

TEST(LockstepSoak, AnHourOfGaitsTurnsAndPushesWithFlatMemoryAndNoAllocation) {
  using G = dds::Gait;
  using M = dds::Mode;
  const double duration = soakSeconds();
  Options o;
  o.config = test::source_path("config/q12.yaml");
  o.duration = duration;
  o.udp_port_base = 43000 + static_cast<int>(::getpid() % 400) * 4;
  o.keep_every = 0;        // nothing kept: the run's own memory must not grow
  o.progress_every = 100;  // every 0.1 s of simulated time
  o.allocation_count = [] { return test::thread_allocation_count(); };
  o.allocation_warmup_s = 10.0;  // the first cycle's first trot has built every problem shape
  const daemon::DaemonConfig config = daemon::loadDaemonConfig(o.config);
  const double walk = 0.6 * config.gaits.max_speed[static_cast<int>(G::kWalk)];
  for (double c = 0.0; c + 60.0 <= duration + 1e-9; c += 60.0) {
    o.events.push_back(command(c + 0.05, M::kStand, G::kTrot, 0.0, 0.0));
    o.events.push_back(command(c + 4.0, M::kLocomote, G::kTrot, 0.5, 0.0));
    o.events.push_back(command(c + 14.0, M::kLocomote, G::kTrot, 0.3, 0.5));
    o.events.push_back(lateralPush(c + 22.0, 40.0));
    o.events.push_back(command(c + 26.0, M::kLocomote, G::kWalk, walk, 0.0));
    o.events.push_back(command(c + 38.0, M::kLocomote, G::kPace, walk, -0.3));
    o.events.push_back(command(c + 48.0, M::kStand, G::kTrot, 0.0, 0.0));
  }
  std::vector<double> rss;
  rss.reserve(static_cast<std::size_t>(duration / 60.0) + 4);
  double z_min = 1e9, forward = 0.0;
  int damped = 0, samples = 0;
  const Result r = run(o, [&](const Sample& s) {
    ++samples;
    if (s.t >= 3.0) z_min = std::min(z_min, s.position.z());
    damped += s.state == static_cast<int>(SafetyState::Damping);
    forward += s.velocity.x() * 0.1;
    if (samples % 600 == 1) {  // every simulated minute
      rss.push_back(residentMb());
      const struct mallinfo2 heap = mallinfo2();
      std::printf(
          "t %6.0f s: resident %.1f MB (heap in use %.2f MB, free %.2f MB), state %d, "
          "z %.3f m, %.0f m walked\n",
          s.t, rss.back(), static_cast<double>(heap.uordblks + heap.hblkhd) / 1048576.0,
          static_cast<double>(heap.fordblks) / 1048576.0, s.state, s.position.z(), forward);
      std::fflush(stdout);
    }
  });
  rss.push_back(residentMb());  // at the end

  std::vector<double> solve_ms;
  for (double s : r.solve_s) solve_ms.push_back(s * 1e3);
  std::sort(solve_ms.begin(), solve_ms.end());
  // After the first simulated minute (the first sample is before the solver's first solve).
  const double rss_first = rss.size() > 2 ? rss[1] : rss.front();
  const double rss_max = *std::max_element(rss.begin(), rss.end());
  // The run keeps one solve time per solve (8 bytes, 100 a second, in one buffer reserved at the
  // start): its pages become resident as they fill, and the memory may grow by that.
  const double solve_times_mb = static_cast<double>(r.solve_s.size()) * 8.0 / 1048576.0;
  std::printf(
      "soak %.0f s simulated: %d solves (median %.2f ms, max %.2f ms), %d failed; tick "
      "allocations %llu, solve allocations %llu in %d solves (every iteration: %llu); CAN frames "
      "lost %llu; resident "
      "%.1f MB after a minute, %.1f MB at the end (%.1f MB of it the solve times kept), %.1f MB "
      "at most; trunk >= %.3f m; %.0f m walked; %zu transitions\n",
      duration, r.solves, solve_ms[solve_ms.size() / 2], solve_ms.back(), r.failed_solves,
      static_cast<unsigned long long>(r.tick_allocations),
      static_cast<unsigned long long>(r.plan_allocations), r.allocating_solves,
      static_cast<unsigned long long>(r.loop_allocations),
      static_cast<unsigned long long>(r.lost_frames), rss_first, rss.back(), solve_times_mb,
      rss_max, z_min, forward, r.transitions.size());
  EXPECT_EQ(damped, 0) << transitions(r);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_GT(z_min, 0.5 * config.robot.standing_height);
  EXPECT_EQ(r.tick_allocations, 0u);
  EXPECT_EQ(r.plan_allocations, 0u) << r.allocating_solves << " solves allocated";
  EXPECT_EQ(r.lost_frames, 0u);
  // Flat: beyond the first minute, at most 1 MB besides the solve times kept.
  if (rss.size() > 2) {
    EXPECT_LT(rss.back() - rss_first - solve_times_mb, 1.0);
  }
}

}  // namespace
}  // namespace quadmpc::lockstep
