#pragma once
// The quadmpc-sim program: its command line and its main loop, in the library so that tests
// can check the parsing and the loop without a separate build of the program.
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmpc::sim {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimOptions {
  std::string config_path;
  std::optional<std::string> scenario_path;
  bool fast = false;
  int priority = 0;  // SCHED_FIFO priority, 0: normal scheduling
  std::optional<double> duration_s;
  std::optional<std::string> out_dir;
  std::vector<std::string> bus_overrides;  // NAME=SPEC
  bool help = false;
};

// Throws UsageError with a one-line reason.
SimOptions parse_sim_options(const std::vector<std::string>& args);
const char* sim_usage();

struct RunSummary {
  long long steps = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  long long late_steps = 0;     // real-time mode: steps that ended after their deadline
  double max_lateness_s = 0.0;  // the worst of them
};

// Runs until the duration, the scenario's end, or `stop` turns true (signal handlers set it).
// Throws the config, scenario, bus and DDS errors of set-up.
RunSummary run_simulator(const SimOptions& options, const std::atomic<bool>& stop);

}  // namespace quadmpc::sim
