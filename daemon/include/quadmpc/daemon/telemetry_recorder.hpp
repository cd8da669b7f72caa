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

  // A write that did not reach its file (a full disk, an I/O error) stops the recording: the
  // files keep what was written before, nothing after, and failure() says which file and why,
  // for the one log line the I/O thread gives it. The robot is not affected.
  bool failed() const { return !failure_.empty(); }
  const std::string& failure() const { return failure_; }

 private:
  void check(const std::ofstream& out, const char* name);

  std::string directory_;
  std::ofstream control_, solves_;
  std::string failure_;
};

}  // namespace quadmpc::daemon
