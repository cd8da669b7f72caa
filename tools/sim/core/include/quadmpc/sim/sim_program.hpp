#pragma once
// The quadmpc-sim program: its command line and its main loop, in the library so that tests
// can check the parsing and the loop without a separate build of the program.
#include <atomic>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SimOptions {
  std::string config_path;
  std::optional<std::string> scenario_path;
  bool fast = false;
  // Real-time mode: the most the simulator fast-forwards to catch up with the wall clock. A
  // longer stall (this VM's host pauses it for 20-130 ms) means the machine stopped both the
  // simulator and the controller: the world pauses with them, as it would for a simulator
  // whose real-time factor drops, instead of moving on commands nobody could update.
  double max_catch_up_s = 0.005;
  int priority = 0;  // SCHED_FIFO priority, 0: normal scheduling
  std::optional<double> duration_s;
  std::optional<std::string> out_dir;
  std::vector<std::string> bus_overrides;  // NAME=SPEC
  std::vector<std::string> mesh_paths;     // --mesh-path DIR, searched before the config's
  // DDS Security (--keystore, --enclave), else ROS 2's ROS_SECURITY_* variables; the
  // simulator stands in for the robot's IMU, so its enclave defaults to /robot.
  std::string keystore, enclave;
  bool view = false;  // a live window (live_view.hpp); without a display it runs headless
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
  long long pauses = 0;         // stalls beyond max_catch_up_s, during which the world paused
  double paused_s = 0.0;        // their total
  std::vector<std::pair<std::string, BusCounters>> buses;  // each bus's frames, by name
};

// Runs until the duration, the scenario's end, or `stop` turns true (signal handlers set it).
// Throws the config, scenario, bus and DDS errors of set-up.
RunSummary run_simulator(const SimOptions& options, const std::atomic<bool>& stop);

}  // namespace quadmpc::sim
