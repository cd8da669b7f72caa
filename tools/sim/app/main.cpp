// quadmpc-sim: the MuJoCo simulator of the robot (usage: quadmpc-sim --help).
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "quadmpc/dds/security.hpp"
#include "quadmpc/sim/sim_program.hpp"

namespace {
std::atomic<bool> g_stop{false};
void request_stop(int) {
  g_stop.store(true);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace quadmpc::sim;
  SimOptions options;
  try {
    options = parse_sim_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const UsageError& e) {
    std::fprintf(stderr, "quadmpc-sim: %s\n\n%s", e.what(), sim_usage());
    return 2;
  }
  if (options.help) {
    std::fputs(sim_usage(), stdout);
    return 0;
  }
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  try {
    const RunSummary s = run_simulator(options, g_stop);
    std::fprintf(stderr,
                 "quadmpc-sim: %lld steps, %.3f s simulated in %.3f s (real-time factor %.2f), "
                 "%lld late steps (worst %.3f ms), %lld machine stalls paused the world for "
                 "%.3f s\n",
                 s.steps, s.sim_time_s, s.wall_time_s,
                 s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0, s.late_steps,
                 s.max_lateness_s * 1e3, s.pauses, s.paused_s);
    for (const auto& [name, c] : s.buses)
      std::fprintf(stderr,
                   "quadmpc-sim: bus %s: %llu frames in, %llu replies sent, %llu lost in and %llu "
                   "out by the loss model, %llu replies the bus refused\n",
                   name.c_str(), static_cast<unsigned long long>(c.frames_in),
                   static_cast<unsigned long long>(c.replies),
                   static_cast<unsigned long long>(c.dropped_in),
                   static_cast<unsigned long long>(c.dropped_out),
                   static_cast<unsigned long long>(c.send_failures));
  } catch (const quadmpc::dds::SecurityError& e) {
    for (const auto& reason : e.reasons())
      std::fprintf(stderr, "quadmpc-sim: %s\n", reason.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
