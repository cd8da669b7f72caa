// The solver thread's loop around MpcPlanner. It never blocks the control thread: estimates
// and policies cross through triple buffers, statistics through an SPSC ring.
#include "quadmpc/daemon/solver_thread.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/monotonic_clock.hpp"
#include "quadmpc/daemon/mpc_planner.hpp"

namespace quadmpc::daemon {

SolverPacing::SolverPacing(double rate_hz, double max_duty_cycle, std::int64_t start_ns)
    : period_ns_(static_cast<std::int64_t>(std::llround(1e9 / rate_hz))),
      rest_per_busy_((1.0 - max_duty_cycle) / max_duty_cycle),
      deadline_ns_(start_ns),
      rest_end_ns_(start_ns) {}

std::int64_t SolverPacing::next(std::int64_t now_ns, bool& rested) {
  deadline_ns_ += period_ns_;
  if (deadline_ns_ < now_ns) deadline_ns_ = now_ns;
  rested = deadline_ns_ < rest_end_ns_;
  if (rested) deadline_ns_ = rest_end_ns_;
  return deadline_ns_;
}

void SolverPacing::solved(std::int64_t started_ns, std::int64_t finished_ns) {
  rest_end_ns_ =
      finished_ns + std::llround(static_cast<double>(finished_ns - started_ns) * rest_per_busy_);
}

bool plannerActive(std::uint8_t safety_state) {
  const auto s = static_cast<SafetyState>(safety_state);
  return s == SafetyState::StandUp || s == SafetyState::Stand || s == SafetyState::Locomote;
}

void runSolverThread(const DaemonConfig& config, std::shared_ptr<const dynamics::Model> model,
                     SharedState& shared) {
  std::unique_ptr<MpcPlanner> planner;
  try {
    planner = std::make_unique<MpcPlanner>(std::move(model), config);
  } catch (const std::exception& e) {
    spdlog::error("solver thread: cannot build the MPC problem: {}", e.what());
    shared.policy.solver_failure.store(true);
    return;
  }
  spdlog::info(
      "solver thread: {}, {} knots x {} s, {} iteration(s) per solve, {} thread(s), parallel "
      "Riccati {}",
      toString(config.solver.method), config.solver.knots, config.solver.dt,
      config.solver.iterations, config.solver.threads, toString(config.solver.parallel_riccati));

  dds::CommandSnapshot command;
  bool active = false;
  std::uint64_t last_tick = 0;
  SolverPacing pacing(config.solver.rate_hz, config.solver.max_duty_cycle, monotonicNowNs());
  std::uint64_t rested = 0;  // solves the duty-cycle limit delayed (the I/O thread logs them)
  const std::int64_t preview_period_ns =
      config.telemetry.plan_rate_hz > 0.0
          ? static_cast<std::int64_t>(1e9 / config.telemetry.plan_rate_hz)
          : 0;
  std::int64_t last_preview_ns = 0;
  while (!shared.stop.load(std::memory_order_relaxed)) {
    bool delayed = false;
    sleepUntilNs(pacing.next(monotonicNowNs(), delayed));
    rested += delayed ? 1 : 0;

    if (const dds::CommandSnapshot* c = shared.solver_commands.read()) command = *c;
    const EstimateSnapshot* estimate = shared.estimates.read();
    const bool want = estimate != nullptr && plannerActive(estimate->safety_state);
    if (!want) {
      if (active) planner->reset();
      active = false;
      continue;
    }
    if (estimate->tick == last_tick) continue;  // the control loop has not ticked since
    last_tick = estimate->tick;
    active = true;

    SolveRecord r;
    Policy& slot = shared.policy.handoff.writeSlot();
    const std::int64_t started = monotonicNowNs();
    const bool ok = planner->plan(*estimate, command, slot);
    pacing.solved(started, monotonicNowNs());
    const PlanStats& st = planner->stats();
    // The viewers' copy first: after publish() the slot belongs to the handoff again.
    if (ok && preview_period_ns > 0 && started - last_preview_ns >= preview_period_ns) {
      shared.plan_preview.writeSlot().copyFrom(slot);
      shared.plan_preview.publish();
      last_preview_ns = started;
    }
    // A NaN or Inf never reaches the control thread. The flag says whether the latest solve
    // failed: while the MPC drives, the safety machine damps on it (and stays in DAMPING);
    // during the stand-up it holds the handover back until a solve succeeds again.
    if (ok) shared.policy.handoff.publish();
    shared.policy.solver_failure.store(!ok);
    r.seq = st.seq;
    r.t_ns = estimate->t_ns;
    r.solve_ns = static_cast<std::int64_t>(st.solve_s * 1e9);
    r.cost = st.cost;
    r.gap_norm = st.gap_norm;
    r.iterations = st.iterations;
    r.vx_cmd = static_cast<float>(st.velocity_command.x());
    r.vy_cmd = static_cast<float>(st.velocity_command.y());
    r.yaw_rate_cmd = static_cast<float>(st.velocity_command.z());
    r.gait = static_cast<std::uint8_t>(st.gait);
    r.contacts = slot.contacts[0];
    r.warm = st.warm;
    r.finite = st.finite;
    r.gains_valid = st.gains_valid;
    r.rested = rested;
    const solver::SolverFDDP& solver = planner->solver();
    const solver::ParallelRiccati choice = solver.parallelRiccatiChoice();
    r.parallel_riccati = choice == solver::ParallelRiccati::kAuto ? -1
                         : choice == solver::ParallelRiccati::kOn ? 1
                                                                  : 0;
    r.serial_backward_us = static_cast<float>(solver.serialBackwardMedian() * 1e6);
    r.parallel_backward_us = static_cast<float>(solver.parallelBackwardMedian() * 1e6);
    shared.solves.push(r);
  }
}

}  // namespace quadmpc::daemon
