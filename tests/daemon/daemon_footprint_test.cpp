// quadmpcd's memory and environment as a process (issue 18, "the locked footprint"): every
// thread runs on a stack of the configured size rather than glibc's 8 MB, and under mlockall the
// whole process stays within 64 MB resident (it was 142 MB with 12 threads of 8 MB stacks).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "child_process.hpp"
#include "dds_test_domain.hpp"
#include "test_paths.hpp"

namespace {

using namespace std::chrono_literals;
using quadmpc::test::Child;
namespace fs = std::filesystem;

struct Mapping {
  unsigned long lo = 0, hi = 0;
};

std::vector<Mapping> readMaps(pid_t pid) {
  std::vector<Mapping> maps;
  std::ifstream in("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(in, line);) {
    Mapping m;
    if (std::sscanf(line.c_str(), "%lx-%lx", &m.lo, &m.hi) == 2) maps.push_back(m);
  }
  return maps;
}

// Each thread's name and the size of the mapping its stack pointer is in (kB; 0 when the
// thread was running, so that the kernel did not report its stack pointer).
std::multimap<std::string, unsigned long> threadStacks(pid_t pid) {
  std::multimap<std::string, unsigned long> stacks;
  const std::vector<Mapping> maps = readMaps(pid);
  const fs::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& task : fs::directory_iterator(tasks)) {
    std::string name;
    std::ifstream(task.path() / "comm") >> name;
    std::ifstream syscall(task.path() / "syscall");
    std::vector<std::string> fields;
    for (std::string f; syscall >> f;) fields.push_back(f);
    unsigned long size = 0;
    if (fields.size() >= 3) {
      const unsigned long sp = std::stoul(fields[fields.size() - 2], nullptr, 16);
      for (const Mapping& m : maps)
        if (m.lo <= sp && sp < m.hi) size = (m.hi - m.lo) / 1024;
    }
    stacks.emplace(name, size);
  }
  return stacks;
}

long statusKb(pid_t pid, const std::string& key) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) return std::stol(line.substr(key.size() + 1));
  return -1;
}

// A daemon on udp:// buses nobody answers (it stays in OFF with every thread running), started
// with the test's environment; `ports` keeps concurrent tests apart.
std::unique_ptr<Child> startDaemon(int ports, const std::string& tag) {
  const int base = ports + static_cast<int>(::getpid() % 500) * 4;
  std::vector<std::string> argv = {
      QUADMPCD_PROGRAM, "--config", quadmpc::test::source_path("config/q12.yaml"), "--set",
      "telemetry.dds_domain=" + std::to_string(quadmpc::test::lockFreeDomain())};
  int port = base;
  for (const char* bus : {"FL", "FR", "RL", "RR"}) {
    argv.push_back("--bus");
    argv.push_back(std::string(bus) + "=udp://127.0.0.1:" + std::to_string(port++));
  }
  const auto log =
      fs::temp_directory_path() / ("quadmpcd-" + tag + "-" + std::to_string(::getpid()) + ".log");
  auto daemon = std::make_unique<Child>(argv, log.string());
  const auto end = std::chrono::steady_clock::now() + 30s;
  while (daemon->output().find("] ready") == std::string::npos &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(20ms);
  return daemon;
}

std::string environmentOf(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/environ");
  std::string env((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (char& c : env)
    if (c == '\0') c = '\n';
  return "\n" + env;
}

// libgomp reads OMP_WAIT_POLICY when it is loaded: the daemon runs itself again with it set
// (passive: idle solver threads sleep), and keeps an operator's own value.
TEST(QuadmpcdEnvironment, RunsWithIdleOpenMpThreadsSleepingUnlessTheOperatorSaysOtherwise) {
  ::unsetenv("OMP_WAIT_POLICY");
  {
    const auto daemon = startDaemon(45700, "omp-unset");
    ASSERT_NE(daemon->output().find("] ready"), std::string::npos) << daemon->output();
    EXPECT_NE(environmentOf(daemon->pid()).find("\nOMP_WAIT_POLICY=passive\n"), std::string::npos);
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait(30s), 0) << daemon->output();
  }
  ::setenv("OMP_WAIT_POLICY", "active", 1);
  {
    const auto daemon = startDaemon(45800, "omp-active");
    ASSERT_NE(daemon->output().find("] ready"), std::string::npos) << daemon->output();
    EXPECT_NE(environmentOf(daemon->pid()).find("\nOMP_WAIT_POLICY=active\n"), std::string::npos);
    daemon->signal(SIGTERM);
    EXPECT_EQ(daemon->wait(30s), 0) << daemon->output();
  }
  ::unsetenv("OMP_WAIT_POLICY");
}

TEST(QuadmpcdFootprint, ThreadsRunOnTheirConfiguredStacksAndTheLockedProcessFitsIn64MB) {
  const auto daemon_ptr = startDaemon(45600, "footprint");
  Child& daemon = *daemon_ptr;
  ASSERT_NE(daemon.output().find("] ready"), std::string::npos) << daemon.output();
  std::this_thread::sleep_for(1s);  // the solver has built its problem and solved

  // A few looks: a thread that is running at the moment shows no stack pointer.
  std::map<std::string, unsigned long> largest;
  std::size_t threads = 0;
  for (int look = 0; look < 10; ++look) {
    const auto stacks = threadStacks(daemon.pid());
    threads = std::max(threads, stacks.size());
    for (const auto& [name, kb] : stacks) largest[name] = std::max(largest[name], kb);
    std::this_thread::sleep_for(100ms);
  }
  const long rss_kb = statusKb(daemon.pid(), "VmRSS");
  const bool locked = daemon.output().find("memory locked (mlockall)") != std::string::npos;
  daemon.signal(SIGTERM);
  EXPECT_EQ(daemon.wait(30s), 0) << daemon.output();

  unsigned long seen = 0;
  for (const auto& [name, kb] : largest) seen = std::max(seen, kb);
  if (seen == 0) GTEST_SKIP() << "/proc/PID/task/*/syscall gave no stack pointer here";
  std::printf("%zu threads; resident %ld kB (%s)\n", threads, rss_kb,
              locked ? "memory locked" : "mlockall refused here");
  for (const auto& [name, kb] : largest)
    std::printf("  %-14s stack mapping %lu kB\n", name.c_str(), kb);
  // The shipped config's sizes (plus glibc's guard page and a few kB of its own bookkeeping).
  const std::map<std::string, unsigned long> want = {
      {"qmpc-control", 256}, {"qmpc-io", 512}, {"qmpc-solver", 1024}};
  for (const auto& [name, kb] : want) {
    ASSERT_TRUE(largest.count(name)) << name << " is not among the threads";
    EXPECT_GE(largest[name], kb) << name;
    EXPECT_LE(largest[name], kb + 16) << name;
  }
  // No thread at all on an 8 MB stack: the libraries' threads got the 256 kB default too.
  for (const auto& [name, kb] : largest) EXPECT_LE(kb, 1024u + 16u) << name;
  if (locked) {
    EXPECT_LE(rss_kb, 64 * 1024) << "resident under mlockall";
  } else {
    std::printf("the 64 MB bound is checked only where mlockall succeeds (root)\n");
  }
}

}  // namespace
