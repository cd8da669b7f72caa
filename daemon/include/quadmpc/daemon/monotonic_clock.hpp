#pragma once
// CLOCK_MONOTONIC in integer nanoseconds, and absolute sleeps on it: the clock every daemon
// thread keeps its deadlines and time stamps on.
#include <time.h>

#include <cerrno>
#include <cstdint>

namespace quadmpc::daemon {

inline std::int64_t monotonicNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = ns / 1'000'000'000;
  ts.tv_nsec = ns % 1'000'000'000;
  return ts;
}

// Sleeps until t_ns (absolute), resuming after signals.
inline void sleepUntilNs(std::int64_t t_ns) {
  const timespec ts = toTimespec(t_ns);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace quadmpc::daemon
