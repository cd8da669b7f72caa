#pragma once
// The solver thread of quadmpcd: it re-plans at solver.rate_hz (absolute deadlines) while the
// MPC may drive, and idles otherwise. Each cycle: take the newest estimate (from the control
// thread) and command (from the I/O thread), run MpcPlanner::plan into the handoff's write slot,
// publish it, and push a SolveRecord for the I/O thread (log, status, report).
#include <cstdint>

#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/spsc_ring.hpp"

namespace quadmpc::daemon {

struct SharedState;

struct SolveRecord {
  std::uint64_t seq = 0;
  std::int64_t t_ns = 0;      // the estimate's time (the policy's t0)
  std::int64_t solve_ns = 0;  // plan() wall time
  double cost = 0.0;
  double gap_norm = 0.0;
  int iterations = 0;
  float vx_cmd = 0, vy_cmd = 0, yaw_rate_cmd = 0;  // after the rate limiter
  std::uint8_t gait = 0;                           // GaitType being executed
  std::uint8_t contacts = 0;                       // planned contacts at knot 0
  bool warm = false;
  bool finite = true;
  bool gains_valid = true;   // the backward pass factorized (PlanStats::gains_valid)
  std::uint64_t rested = 0;  // solves so far that the duty-cycle limit delayed
  // The backward pass: -1 while solver.parallel_riccati auto still measures, 0 serial,
  // 1 parallel; with the two medians auto compared (µs, 0 before).
  std::int8_t parallel_riccati = 0;
  float serial_backward_us = 0, parallel_backward_us = 0;
};
using SolveRing = SpscRing<SolveRecord, 1024>;

// When the solver thread starts its solves: on absolute deadlines a period apart; after an
// overrun at once, without catching up the missed ones; and never before the rest the duty-cycle
// limit asks after each solve (SolverConfig::max_duty_cycle says why).
class SolverPacing {
 public:
  SolverPacing(double rate_hz, double max_duty_cycle, std::int64_t start_ns);
  // The next start, at or after now_ns; `rested` tells whether the rest delayed it.
  std::int64_t next(std::int64_t now_ns, bool& rested);
  // A solve ran from started_ns to finished_ns.
  void solved(std::int64_t started_ns, std::int64_t finished_ns);

 private:
  std::int64_t period_ns_;
  double rest_per_busy_;
  std::int64_t deadline_ns_;
  std::int64_t rest_end_ns_;
};

// Whether the MPC should be planning in this safety state: while it drives (STAND, LOCOMOTE)
// and during STAND_UP, so that a warm policy is ready when the stand-up completes.
bool plannerActive(std::uint8_t safety_state);

// Runs until shared.stop. Builds its MpcPlanner first (allocation happens there); a failure
// to build is logged and flagged as a solver failure.
void runSolverThread(const DaemonConfig& config, std::shared_ptr<const dynamics::Model> model,
                     SharedState& shared);

}  // namespace quadmpc::daemon
