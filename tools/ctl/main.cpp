// quadmpc-ctl: command and watch a quadmpc daemon over DDS (see --help).
#include <quadmpc/dds/error.hpp>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>

#include "actions.hpp"
#include "cli.hpp"

namespace {

std::atomic<bool> g_interrupted{false};

extern "C" void on_signal(int) {
  g_interrupted.store(true);
}

void print_help() {
  fmt::print(
      "usage: quadmpc-ctl COMMAND [OPTIONS]\n"
      "\n"
      "Commands a quadmpc daemon over DDS (ROS 2 compatible topics). Needs CYCLONEDDS_URI\n"
      "pointing at the same Cyclone DDS config as the daemon (e.g. config/dds/loopback.xml).\n"
      "\n"
      "commands:\n"
      "  stand                   stand up / hold a stand        (rt/quadmpc/gait_cmd)\n"
      "  sit                     sit down                       (rt/quadmpc/gait_cmd)\n"
      "  damp                    motors to damping              (rt/quadmpc/gait_cmd)\n"
      "  walk [--vx M/S] [--vy M/S] [--yaw RAD/S] [--gait G]\n"
      "       [--period S] [--duty F] [--step-height M] [--body-height M]\n"
      "       [--duration S] [--rate HZ] [--once]\n"
      "                          locomote: the gait on rt/quadmpc/gait_cmd, the velocity on\n"
      "                          rt/cmd_vel, repeated at --rate (10 Hz) until --duration\n"
      "                          passes or Ctrl-C, then a zero velocity. G: stand, trot "
      "(default),\n"
      "                          walk, pace, bound, pronk\n"
      "  estop [--reason TEXT]   latch the e-stop               (rt/quadmpc/estop)\n"
      "  clear-estop             clear the e-stop               (rt/quadmpc/estop)\n"
      "  status [--watch] [--timeout S]\n"
      "                          show rt/quadmpc/status once, or live with --watch\n"
      "  echo TOPIC [--count N] [--timeout S]\n"
      "                          print each sample as one JSON line; TOPIC as rt/name, /name\n"
      "                          or name. Known topics:\n"
      "{}"
      "\n"
      "common options:\n"
      "  --domain N              DDS domain (default: $ROS_DOMAIN_ID, else 0)\n"
      "  --wait S                how long to look for the daemon (default 2)\n"
      "  --keystore DIR          DDS Security keystore (quadmpc-keys); default: ROS 2's\n"
      "                          ROS_SECURITY_KEYSTORE when ROS_SECURITY_ENABLE=true\n"
      "  --enclave NAME          the keystore's enclave to act as (default /operator; an\n"
      "                          observer may only watch, an estop only stop)\n"
      "  -h, --help              this text\n"
      "\n"
      "exit codes: 0 ok, 1 DDS error, 2 bad command line, 3 no daemon seen within --wait,\n"
      "            4 fewer samples than --count before --timeout\n",
      quadmpc::ctl::known_topics());
}

int run(int argc, char** argv) {
  using namespace quadmpc::ctl;
  const Cli cli(argc, argv, {"help", "watch", "once"});
  if (cli.has("help") || cli.command() == "help") {
    print_help();
    return kOk;
  }
  if (cli.command().empty()) throw UsageError("no command given");
  const std::string& command = cli.command();
  if (command != "echo" && !cli.positional().empty()) {
    throw UsageError("unexpected argument '" + cli.positional()[0] + "'");
  }
  const long domain = cli.integer("domain", quadmpc::dds::ros_domain_id_from_environment());
  if (domain > 232) throw UsageError("--domain must be 0..232");
  const double wait_s = cli.number("wait", 2.0);
  if (wait_s < 0.0) throw UsageError("--wait must be >= 0");

  const auto security = quadmpc::dds::planSecurity(quadmpc::dds::securityFromCommandLine(
      cli.text("keystore", ""), cli.text("enclave", ""), "/operator"));
  quadmpc::dds::Participant participant(static_cast<dds_domainid_t>(domain), security);
  Context context{participant, std::chrono::milliseconds(static_cast<long>(wait_s * 1000.0)),
                  g_interrupted};
  if (command == "stand" || command == "sit" || command == "damp") {
    return send_mode(context, cli);
  }
  if (command == "walk") return walk(context, cli);
  if (command == "estop") return send_estop(context, true, cli);
  if (command == "clear-estop") return send_estop(context, false, cli);
  if (command == "status") return status(context, cli);
  if (command == "echo") return echo(context, cli);
  throw UsageError("unknown command '" + command + "'");
}

}  // namespace

int main(int argc, char** argv) {
  // stdout carries data (JSON lines, tables); every log line goes to stderr.
  spdlog::set_default_logger(spdlog::stderr_color_st("quadmpc-ctl"));
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(argc, argv);
  } catch (const quadmpc::ctl::UsageError& e) {
    fmt::print(stderr, "quadmpc-ctl: {}\n(see quadmpc-ctl --help)\n", e.what());
    return quadmpc::ctl::kUsage;
  } catch (const quadmpc::dds::SecurityError& e) {
    for (const auto& reason : e.reasons()) fmt::print(stderr, "quadmpc-ctl: {}\n", reason);
    return quadmpc::ctl::kFailure;
  } catch (const quadmpc::dds::DdsError& e) {
    fmt::print(stderr, "quadmpc-ctl: DDS error: {}\n", e.what());
    return quadmpc::ctl::kFailure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "quadmpc-ctl: {}\n", e.what());
    return quadmpc::ctl::kFailure;
  }
}
