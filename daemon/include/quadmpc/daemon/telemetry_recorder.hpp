#pragma once
// Optional CSV recording of the daemon's telemetry for reports and offline analysis
// (`quadmpcd --record DIR`): DIR/control.csv gets one row per control tick, DIR/solves.csv one
// row per MPC solve. Written by the I/O thread from the rings it drains, never by the
// real-time threads; times are CLOCK_MONOTONIC seconds.
#include <fstream>
#include <string>

#include "quadmpc/daemon/solver_thread.hpp"
#include "quadmpc/daemon/telemetry_ring.hpp"

namespace quadmpc::daemon {

class TelemetryRecorder {
 public:
  // Creates DIR (and parents) and both files; throws std::runtime_error naming the path.
  explicit TelemetryRecorder(const std::string& directory);
  void tick(const TelemetryRecord& r);
  void solve(const SolveRecord& r);
  void flush();

 private:
  std::ofstream control_, solves_;
};

}  // namespace quadmpc::daemon
