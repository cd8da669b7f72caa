// libFuzzer target: quadmpcd's config loader (parseDaemonConfig), with robot.urdf resolved
// against config/ so the shipped configs load their real robots. Comment lines
// "# --set KEY=VALUE" and "# --bus NAME=SPEC" of the input become the command line's settings and
// bus overrides as well.
//
// Any input must either be refused with DaemonConfigError, carrying at least one message, or
// give a config the daemon can start from: what quadmpcd does with it next (the model with
// armature, the control core's configuration, the command filter) must not throw. Anything
// else escaping is a crash of the daemon at start.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/dds/command_filter.hpp"

using namespace quadmpc;

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

// The values of the comment lines that start with `prefix`.
std::vector<std::string> commentOptions(std::string_view text, std::string_view prefix) {
  std::vector<std::string> values;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    if (line.starts_with(prefix)) values.emplace_back(line.substr(prefix.size()));
    start = end + 1;
  }
  return values;
}

void checkStartable(const daemon::DaemonConfig& c) {
  require(c.motors.motors.size() == daemon::kNumJoints);
  require(std::isfinite(c.control.rate_hz) && c.control.rate_hz > 0.0);
  require(c.solver.knots >= 1 && c.solver.dt > 0.0 && std::isfinite(c.solver.dt));
  const dynamics::Model model = daemon::buildRobotModel(c);
  const daemon::ControlCoreConfig core = daemon::makeControlCoreConfig(c, model);
  for (const double limit : core.evaluator.torque_limit)
    require(std::isfinite(limit) && limit > 0.0);
  dds::GaitParameters initial;  // as the daemon's I/O thread builds its filter
  initial.step_period = c.gaits.step_period;
  initial.duty_factor = c.gaits.duty_factor;
  initial.step_height = c.gaits.step_height;
  initial.body_height = c.gaits.body_height;
  const dds::CommandFilter filter(c.commands, initial, [](std::string_view) {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  daemon::DaemonConfig config;
  try {
    config = daemon::parseDaemonConfig(text, QUADMPC_FUZZ_CONFIG_DIR "/fuzzed.yaml",
                                       commentOptions(text, "# --bus "),
                                       commentOptions(text, "# --set "));
  } catch (const daemon::DaemonConfigError& e) {
    require(!e.errors().empty());
    for (const auto& message : e.errors()) require(!message.empty());
    return 0;
  }
  checkStartable(config);
  return 0;
}
