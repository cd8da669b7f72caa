// quadmpc-canlog: the user's window on the motor buses.
//   record IFACE... -o FILE [--duration S] [--count N]
//   replay FILE [--map DEST=SRC]... [--speed X] [--loop [N]]
//   decode FILE --config CONFIG [--map IFACE=BUS]...
//   clock FILE -o OUT [--period-us N]
#include <fmt/format.h>

#include <exception>
#include <stdexcept>

#include "commands.hpp"

namespace {

constexpr const char* kUsage = R"(usage: quadmpc-canlog <command> ...

  record IFACE... -o FILE [--duration S] [--count N]
      Write the traffic of the interfaces (can0, vcan1, or NAME=udp://127.0.0.1:PORT) to FILE in
      candump -l format, until Ctrl-C, S seconds or N frames.
  replay FILE [--map DEST=SRC]... [--speed X] [--loop [N]]
      Send a candump log with its original timing. --map sends frames logged on SRC to DEST
      (canplayer's assignments; with any --map, unmapped interfaces are skipped). --speed 2
      plays twice as fast. --loop repeats forever, or N times.
  decode FILE --config CONFIG [--map IFACE=BUS]...
      Print the motor commands and feedback of a log as CSV, in joint units, using the
      buses:/motors: table of CONFIG (a robot YAML). Log interfaces match a bus's spec or name;
      --map reads IFACE as BUS (e.g. vcan0=can0).
  clock FILE -o OUT [--period-us N]
      Write FILE to OUT with replay clock frames every N us (1000), on every interface of the
      log: `quadmpcd --replay --replay-clock log` then ticks on the log's time, however fast or
      unevenly replay or canplayer plays OUT.
)";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string_view(argv[1]) == "--help" || std::string_view(argv[1]) == "-h") {
    fmt::print(argc < 2 ? stderr : stdout, "{}", kUsage);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  try {
    if (command == "record") return quadmpc::canlog::record(args);
    if (command == "replay") return quadmpc::canlog::replay(args);
    if (command == "decode") return quadmpc::canlog::decode(args);
    if (command == "clock") return quadmpc::canlog::clock(args);
    throw quadmpc::canlog::UsageError{"unknown command '" + command + "'"};
  } catch (const quadmpc::canlog::UsageError& e) {
    fmt::print(stderr, "quadmpc-canlog: {}\n\n{}", e.message, kUsage);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "quadmpc-canlog {}: {}\n", command, e.what());
    return 1;
  }
}
