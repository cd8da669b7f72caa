// A stand-in for the daemon's DDS I/O thread, run as a separate process by the integration
// tests: it takes commands through CommandInput and CommandFilter and publishes
// rt/quadmpc/status through StatusWriter, exactly as the daemon wires them.
//
//   dds_status_peer --domain N [--seconds S] [--rate HZ] [--timeout S] [--decay S]
//                   [--lease S] [--keystore DIR --enclave NAME]
//
// With --keystore it joins under DDS Security as the daemon would (enforced, planSecurity),
// and exits 3 with the reasons on stderr when the enclave is refused.
// Status reports 12 motors (fixed made-up temperatures) and two buses, mode = the commanded
// mode (MODE_FAULT with FAULT_ESTOP while the e-stop is latched), and solver figures that count
// up so a reader can tell samples apart.
#include <quadmpc/dds/command_input.hpp>
#include <quadmpc/dds/status_writer.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

struct Options {
  int domain = 0;
  double seconds = 20.0;
  double rate = 50.0;
  quadmpc::dds::CommandLimits limits;
  std::string keystore, enclave;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const double value = std::strtod(argv[i + 1], nullptr);
    if (flag == "--keystore")
      o.keystore = argv[i + 1];
    else if (flag == "--enclave")
      o.enclave = argv[i + 1];
    else if (flag == "--lease")
      o.limits.command_lease_s = value;
    else if (flag == "--domain")
      o.domain = static_cast<int>(value);
    else if (flag == "--seconds")
      o.seconds = value;
    else if (flag == "--rate")
      o.rate = value;
    else if (flag == "--timeout")
      o.limits.velocity_timeout_s = value;
    else if (flag == "--decay")
      o.limits.velocity_decay_s = value;
    else
      return false;
  }
  return argc % 2 == 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadmpc::dds;
  Options options;
  if (!parse(argc, argv, options)) {
    std::fprintf(stderr,
                 "usage: dds_status_peer --domain N [--seconds S] [--rate HZ] "
                 "[--timeout S] [--decay S] [--lease S] [--keystore DIR --enclave NAME]\n");
    return 2;
  }
  SecurityPlan security;
  try {
    security = planSecurity(securityFromCommandLine(options.keystore, options.enclave, "/robot"));
  } catch (const SecurityError& e) {
    for (const auto& reason : e.reasons())
      std::fprintf(stderr, "dds_status_peer: %s\n", reason.c_str());
    return 3;
  }
  Participant participant(options.domain, security);
  CommandFilter filter(options.limits);
  CommandInput input(participant, filter);
  StatusWriter status(participant);
  WaitSet waitset(participant);
  input.attach(waitset, 1);

  StatusReport report;
  for (int i = 0; i < 12; ++i) {
    report.motors.push_back({"joint_" + std::to_string(i), 1, 30.0f + static_cast<float>(i),
                             35.0f + static_cast<float>(i), 0.001f});
  }
  report.buses.push_back({"can0", 0, 0, 0, 0, 0, 0});
  report.buses.push_back({"can1", 0, 0, 0, 0, 0, 0});

  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / options.rate));
  const std::int64_t start = monotonic_now_ns();
  const std::int64_t end = start + static_cast<std::int64_t>(options.seconds * 1e9);
  std::int64_t next_status = start;
  std::uint64_t published = 0;
  for (;;) {
    const std::int64_t now = monotonic_now_ns();
    if (now >= end) break;
    input.poll(now);
    if (now >= next_status) {
      const CommandSnapshot& snapshot = filter.snapshot();
      report.stamp_ns = now;
      report.command = snapshot;
      report.last_rejection = filter.last_rejection();
      report.mode =
          snapshot.estop_latched ? kStatusModeFault : static_cast<std::uint8_t>(snapshot.gait.mode);
      report.fault_mask = snapshot.estop_latched ? 1u : 0u;
      report.solver_iterations = static_cast<std::uint32_t>(published % 7);
      report.solver_rate = 100.0;
      for (BusReport& bus : report.buses) bus.tx_frames = published * 12;
      if (!status.publish(report)) return 1;
      ++published;
      next_status += period.count();
    }
    const std::int64_t wait_ns = std::max<std::int64_t>(0, next_status - monotonic_now_ns());
    waitset.wait(std::chrono::nanoseconds(wait_ns));
  }
  return 0;
}
