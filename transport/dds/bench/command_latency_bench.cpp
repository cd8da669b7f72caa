// Command-to-reception latency over Cyclone DDS on loopback, between two processes.
//
// The benchmark process writes a GaitCommand on rt/quadmpc/gait_cmd (command QoS: reliable,
// keep-last 1) stamped with CLOCK_MONOTONIC; a child process (this program, re-run with
// --echo-child) waits on a waitset like the daemon's I/O thread, takes it, and answers on a
// side topic with its own CLOCK_MONOTONIC reception time. Both processes share the clock, so
// reception - send is the one-way latency. Reported: mean (as the benchmark time), median and
// p99 (as counters, in microseconds).
//
// Three variants: /0 without DDS Security, /1 with it and the commands signed, /2 signed and
// encrypted (keystores made at start by tools/keys/quadmpc-keys; the sender is an operator, the
// child the robot). Also reported: discovery_ms, from creating the sender's participant to
// the child's reader being matched, and child_cpu_us, the receiving process's CPU time per
// command (user + system), which is what the daemon's I/O thread pays for each command.
//
//   CYCLONEDDS_URI=file://$PWD/config/dds/loopback.xml dds_command_latency_bench
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <quadmpc/dds/command_input.hpp>
#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/topic_names.hpp>
#include <quadmpc/dds/writer.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

extern char** environ;

namespace {

using namespace quadmpc::dds;
using namespace std::chrono_literals;

// A topic the robot's enclave may publish (tools/keys/quadmpc-keys grants rt/quadmpc/sim/*).
constexpr const char* kEchoTopic = "rt/quadmpc/sim/bench_echo";

dds_domainid_t bench_domain() {
  return static_cast<dds_domainid_t>(200 + getpid() % 30);
}

SecurityPlan planFor(const std::string& keystore, const std::string& enclave) {
  if (keystore.empty()) return {};
  return planSecurity(securityFromCommandLine(keystore, enclave, enclave));
}

// Keystores for the secure variants, made once per run in a scratch directory.
class BenchKeystores {
 public:
  BenchKeystores() {
    char pattern[] = "/tmp/quadmpc-bench-keys-XXXXXX";
    if (mkdtemp(pattern) == nullptr) return;
    dir_ = pattern;
    ok_ = make(signed_root(), "--sign-commands-only") && make(encrypted_root(), "");
  }
  ~BenchKeystores() {
    if (!dir_.empty()) std::system(("rm -rf " + dir_).c_str());
  }
  bool ok() const { return ok_; }
  std::string root(int variant) const {
    return variant == 0 ? "" : variant == 1 ? signed_root() : encrypted_root();
  }

 private:
  std::string signed_root() const { return dir_ + "/signed"; }
  std::string encrypted_root() const { return dir_ + "/encrypted"; }
  static bool make(const std::string& root, const std::string& options) {
    const std::string tool = QUADMPC_KEYS_TOOL;
    return std::system((tool + " create " + root + " " + options + " >/dev/null && " + tool +
                        " enclave " + root + " /robot --role robot >/dev/null && " + tool +
                        " enclave " + root + " /operator --role operator >/dev/null")
                           .c_str()) == 0;
  }
  std::string dir_;
  bool ok_ = false;
};

// user + system CPU time of process `pid`, from /proc/<pid>/stat, in microseconds.
double process_cpu_us(pid_t pid) {
  std::FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (f == nullptr) return 0.0;
  char text[1024] = {};
  const std::size_t n = std::fread(text, 1, sizeof text - 1, f);
  std::fclose(f);
  text[n] = '\0';
  // Fields after the command name (which may hold spaces) start after the last ')'.
  const char* rest = std::strrchr(text, ')');
  unsigned long utime = 0, stime = 0;
  if (rest == nullptr ||
      std::sscanf(rest + 2, "%*c %*d %*d %*d %*d %*d %*u %*u %*u %*u %*u %lu %lu", &utime,
                  &stime) != 2)
    return 0.0;
  return static_cast<double>(utime + stime) * 1e6 / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// The child: take each command as the daemon would and report when it arrived.
int run_echo_child(dds_domainid_t domain, const std::string& keystore) {
  Participant participant(domain, planFor(keystore, "/robot"));
  Topic<msg::GaitCommand> commands(participant, topics::kGaitCommand);
  Topic<msg::GaitCommand> echoes(participant, kEchoTopic);
  Reader<msg::GaitCommand> reader(participant, commands, Qos::command());
  Writer<msg::GaitCommand> writer(participant, echoes, Qos::command());
  WaitSet waitset(participant);
  waitset.attach_reader(reader.handle(), 1);
  Sample<msg::GaitCommand> sample;
  for (;;) {
    waitset.wait(1s);
    while (reader.take(sample).value()) {
      const std::int64_t received = monotonic_now_ns();
      msg::GaitCommand reply = sample.get();  // shallow: strings stay owned by `sample`
      reply.velocity.linear.x = static_cast<double>(received);
      if (!writer.write(reply)) return 1;
    }
    if (getppid() == 1) return 0;  // the benchmark is gone
  }
}

class EchoChild {
 public:
  EchoChild(dds_domainid_t domain, std::string keystore) {
    std::string self = "/proc/self/exe";
    std::string flag = "--echo-child";
    std::string domain_text = std::to_string(domain);
    char* argv[] = {self.data(), flag.data(), domain_text.data(), keystore.data(), nullptr};
    if (posix_spawn(&pid_, self.c_str(), nullptr, nullptr, argv, environ) != 0) pid_ = -1;
  }
  ~EchoChild() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[index];
}

void BM_CommandToReception(benchmark::State& state) {
  static const BenchKeystores keystores;
  const int variant = static_cast<int>(state.range(0));
  if (variant > 0 && !keystores.ok()) {
    state.SkipWithError("could not make the keystores (tools/keys/quadmpc-keys)");
    return;
  }
  const dds_domainid_t domain = bench_domain();
  EchoChild child(domain, keystores.root(variant));
  const auto discovery_start = std::chrono::steady_clock::now();
  Participant participant(domain, planFor(keystores.root(variant), "/operator"));
  Topic<msg::GaitCommand> commands(participant, topics::kGaitCommand);
  Topic<msg::GaitCommand> echoes(participant, kEchoTopic);
  Writer<msg::GaitCommand> writer(participant, commands, Qos::command());
  Reader<msg::GaitCommand> reader(participant, echoes, Qos::command());
  WaitSet waitset(participant);
  waitset.attach_reader(reader.handle(), 1);
  if (!child.running() || !writer.wait_for_readers(1, 10s)) {
    state.SkipWithError("echo child did not come up");
    return;
  }
  const double discovery_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - discovery_start)
          .count();
  while (reader.matched_writers() < 1) dds_sleepfor(DDS_MSECS(5));
  dds_sleepfor(DDS_MSECS(200));  // let discovery settle in both directions
  const double child_cpu_start = process_cpu_us(child.pid());

  msg::GaitCommand command = to_gait_command({}, {});
  Sample<msg::GaitCommand> reply;
  std::vector<double> latencies_us;
  latencies_us.reserve(100'000);
  std::uint64_t sequence = 0;
  for (auto _ : state) {
    const std::int64_t sent = monotonic_now_ns();
    command.header.stamp = to_time(sent);
    command.velocity.angular.x = static_cast<double>(++sequence);
    if (!writer.write(command)) {
      state.SkipWithError("write failed");
      return;
    }
    bool got = false;
    while (!got) {
      if (waitset.wait(2s) == 0) {
        state.SkipWithError("no echo within 2 s");
        return;
      }
      while (reader.take(reply).value()) {
        if (reply->velocity.angular.x == static_cast<double>(sequence)) got = true;
      }
    }
    const double latency_s = (reply->velocity.linear.x - static_cast<double>(sent)) * 1e-9;
    state.SetIterationTime(latency_s);
    latencies_us.push_back(latency_s * 1e6);
  }
  state.counters["child_cpu_us"] =
      (process_cpu_us(child.pid()) - child_cpu_start) / static_cast<double>(latencies_us.size());
  state.counters["discovery_ms"] = discovery_ms;
  state.counters["median_us"] = percentile(latencies_us, 0.5);
  state.counters["p99_us"] = percentile(latencies_us, 0.99);
  state.counters["max_us"] = percentile(latencies_us, 1.0);
}
BENCHMARK(BM_CommandToReception)
    ->ArgName("security")  // 0 none, 1 signed, 2 signed and encrypted
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5);

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--echo-child") == 0) {
    return run_echo_child(static_cast<dds_domainid_t>(std::atoi(argv[2])), argv[3]);
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
