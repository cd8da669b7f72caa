// The solver thread's loop around MpcPlanner. It never blocks the control thread: estimates
// and policies cross through triple buffers, statistics through an SPSC ring.
#include "quadmpc/daemon/solver_thread.hpp"

#include <cmath>

#include <spdlog/spdlog.h>

#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/monotonic_clock.hpp"
#include "quadmpc/daemon/mpc_planner.hpp"

namespace quadmpc::daemon {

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
  spdlog::info("solver thread: {} knots x {} s, {} iteration(s) per solve, {} thread(s)",
               config.solver.knots, config.solver.dt, config.solver.iterations,
               config.solver.threads);

  dds::CommandSnapshot command;
  bool active = false;
  std::uint64_t last_tick = 0;
  const auto period = static_cast<std::int64_t>(std::llround(1e9 / config.solver.rate_hz));
  std::int64_t deadline = monotonicNowNs();
  while (!shared.stop.load(std::memory_order_relaxed)) {
    // Absolute deadlines; a solve that overran starts the next one at once, without trying to
    // catch up the missed ones.
    deadline += period;
    const std::int64_t now = monotonicNowNs();
    if (deadline < now) deadline = now;
    sleepUntilNs(deadline);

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
    const bool ok = planner->plan(*estimate, command, slot);
    const PlanStats& st = planner->stats();
    if (ok) {
      shared.policy.handoff.publish();
    } else {
      // A NaN or Inf never reaches the control thread; the safety machine damps.
      shared.policy.solver_failure.store(true);
    }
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
    shared.solves.push(r);
  }
}

}  // namespace quadmpc::daemon
