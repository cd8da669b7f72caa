#include <charconv>
#include <cmath>

#include "quadmpc/sim/sim_program.hpp"

namespace quadmpc::sim {

const char* sim_usage() {
  return R"(usage: quadmpc-sim --config FILE [options]

The MuJoCo simulator of the robot in FILE (config/<robot>.yaml), standing in for it at the
hardware boundary: its motors answer DaMiao MIT frames on the configured CAN buses, its IMU
publishes on rt/imu, and the ground truth on rt/quadmpc/sim/ground_truth.

options:
  --config FILE       robot config with buses:, motors:, robot: and simulator: sections
  --scenario FILE     timed events (pushes, payload, motor faults, frame loss, commands, stop)
  --fast              run as fast as possible instead of in real time
  --max-catch-up S    in real time, when the machine stalls the simulator by more than S
                      seconds (default 0.005), the simulated world pauses with it instead of
                      fast-forwarding on commands the controller could not update; 0 never
                      catches up, a large value always does
  --duration S        stop after S seconds of simulated time
  --priority N        run at SCHED_FIFO priority N (1..99) where permitted, so a loaded
                      machine does not delay the simulated robot (below the daemon's control
                      thread, e.g. 50)
  --out DIR           write DIR/ground_truth.csv and DIR/<bus>.log (candump -l format)
  --bus NAME=SPEC     put bus NAME on SPEC instead (e.g. FL=udp://127.0.0.1:47000); repeatable
  --mesh-path DIR     look for package://PKG/rest meshes as DIR/PKG/rest or DIR/rest, before
                      the config's robot.mesh_search_path; repeatable
  --keystore DIR      DDS Security keystore (tools/keys/quadmpc-keys); default: ROS 2's
                      ROS_SECURITY_KEYSTORE when ROS_SECURITY_ENABLE=true
  --enclave NAME      the enclave to publish the IMU as (default /robot). A scenario that
                      sends commands needs an enclave allowed to (role operator)
  --view              show the robot in a window (mouse: orbit, pan, zoom; space: pause the
                      picture; F: follow the robot); drawn on its own thread at up to 30 Hz,
                      so it never slows the simulation. Without a display it says so and runs
                      headless; closing the window ends the view, not the simulation
  --help              this text

Stops cleanly on SIGINT and SIGTERM. Exit status: 0 done, 1 error, 2 bad command line.
)";
}

namespace {
double parse_seconds(const std::string& option, const std::string& text, bool zero_allowed) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value) ||
      value < 0.0 || (value == 0.0 && !zero_allowed)) {
    throw UsageError(option + ": expected a " + (zero_allowed ? "non-negative" : "positive") +
                     " number of seconds, got '" + text + "'");
  }
  return value;
}
}  // namespace

SimOptions parse_sim_options(const std::vector<std::string>& args) {
  SimOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value");
      return args[++i];
    };
    if (arg == "--help" || arg == "-h") {
      options.help = true;
    } else if (arg == "--config") {
      options.config_path = value();
    } else if (arg == "--scenario") {
      options.scenario_path = value();
    } else if (arg == "--fast") {
      options.fast = true;
    } else if (arg == "--duration") {
      options.duration_s = parse_seconds(arg, value(), false);
    } else if (arg == "--max-catch-up") {
      options.max_catch_up_s = parse_seconds(arg, value(), true);
    } else if (arg == "--priority") {
      const std::string& text = value();
      int n = 0;
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
      if (ec != std::errc() || end != text.data() + text.size() || n < 1 || n > 99)
        throw UsageError("--priority: expected 1..99, got '" + text + "'");
      options.priority = n;
    } else if (arg == "--out") {
      options.out_dir = value();
    } else if (arg == "--bus") {
      const std::string& spec = value();
      if (spec.find('=') == std::string::npos) {
        throw UsageError("--bus: expected NAME=SPEC, got '" + spec + "'");
      }
      options.bus_overrides.push_back(spec);
    } else if (arg == "--view") {
      options.view = true;
    } else if (arg == "--mesh-path") {
      options.mesh_paths.push_back(value());
    } else if (arg == "--keystore") {
      options.keystore = value();
    } else if (arg == "--enclave") {
      options.enclave = value();
    } else {
      throw UsageError("unknown argument '" + arg + "'");
    }
  }
  if (!options.help && options.config_path.empty()) throw UsageError("--config FILE is required");
  return options;
}

}  // namespace quadmpc::sim
