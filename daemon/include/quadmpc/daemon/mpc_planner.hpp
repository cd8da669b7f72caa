#pragma once
// One MPC cycle of the solver thread, without any I/O or threading: from the newest state
// estimate and command to a time-stamped policy.
//
//   1. the gait scheduler follows the estimate's clock and sets the contact schedule over the
//      horizon (the commanded gait while the safety machine is in LOCOMOTE, else stand, with
//      the command's step period and duty factor for the two-beat gaits); the knots are spaced
//      so that the horizon covers the executed gait's whole cycle (horizonKnotDt);
//   2. the foothold planner picks each foot's next touchdown (Raibert, capture point,
//      centrifugal term) from the estimated velocity, and the locomotion problem's knots are
//      updated in place (contacts, swing arcs to those footholds, references);
//   3. the previous solution is shifted by the elapsed time (the warm start);
//   4. a fixed number of solver iterations run (solver.method: Box-FDDP, FDDP or ProxDDP, whose
//      multipliers shift with the knots like the trajectory);
//   5. the result is written, every field, into the policy slot the caller hands in.
//
// Allocation-free after the first plan() (the tests count allocations).
#include <array>
#include <cstdint>
#include <memory>

#include "quadmpc/daemon/command_rate_limiter.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/estimate_mailbox.hpp"
#include "quadmpc/daemon/foothold_planner.hpp"
#include "quadmpc/daemon/gait_scheduler.hpp"
#include "quadmpc/daemon/policy.hpp"
#include "quadmpc/dds/commands.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"
#include "quadmpc/solver/warm_start.hpp"

namespace quadmpc::daemon {

struct PlanStats {
  std::uint64_t seq = 0;
  double solve_s = 0.0;  // wall time of the whole plan() call
  double cost = 0.0;
  double gap_norm = 0.0;
  int iterations = 0;
  // The plan's largest constraint violation (friction cone and normal force in N, limits in
  // rad, rad/s, N·m, clearance in m): what ProxDDP drives to zero and the penalties trade off.
  double constraint_violation = 0.0;
  double mu = 0.0;     // ProxDDP's penalty parameter (0 for the other methods)
  bool warm = false;   // started from the shifted previous solution
  bool finite = true;  // the solution had no NaN or Inf (else nothing was published)
  // The solver completed a backward pass: its gains are usable (else nothing was published).
  // A diverged warm start can leave every regularization failing: the policy would carry the
  // guess and half-overwritten gains, and the next plan would warm-start from that guess.
  bool gains_valid = true;
  // Warm starts dropped because their gaps stayed open (kStuckGap for kStuckSolves solves).
  std::uint64_t cold_restarts = 0;
  Eigen::Vector3d velocity_command = Eigen::Vector3d::Zero();  // after the rate limiter
  Eigen::Vector2d velocity_trim = Eigen::Vector2d::Zero();     // added to it (vx, vy)
  GaitType gait = GaitType::Stand;
};

// A warm start whose dynamics gaps stay above kStuckGap for kStuckSolves solves in a row is
// stuck, not converging: a stand-up planned from a sitting estimate left bison and lynx with
// gaps of 6-33 and costs of 1e5-1e7 for 1-2 s, and the MPC took over from that plan and fell.
// Converging plans close their gaps within a few solves (the q12 demo's longest run above 2 was
// 27 solves, during a sit-down).
inline constexpr double kStuckGap = 2.0;
inline constexpr int kStuckSolves = 40;

// Counts the solves whose gaps stayed above kStuckGap; says when to drop the warm start.
class StuckWarmStart {
 public:
  // After each published solve: true when the next solve should start cold.
  bool drop(double gap_norm) {
    run_ = gap_norm > kStuckGap ? run_ + 1 : 0;
    if (run_ < kStuckSolves) return false;
    run_ = 0;
    return true;
  }
  void reset() { run_ = 0; }

 private:
  int run_ = 0;
};

// The knot spacing of the horizon for a gait cycle of `period_s`: the horizon (knots × dt) covers
// at least one whole cycle, so that every foot's next stance and swing are in it (a q12 walk
// planned over half its 1 s cycle went at 0.08 m/s for 0.3 commanded: the plan never saw a
// foot's stance end). Never finer than solver.dt, never coarser than kMaxKnotDt.
inline constexpr double kMaxKnotDt = 0.025;  // s; kd·dt stays ≤ 1.25 for the contact's Baumgarte kd
double horizonKnotDt(double solver_dt, int knots, double period_s);

// The locomotion settings the daemon's config describes (knots, dt, friction, weights).
solver::LocomotionSettings locomotionSettings(const DaemonConfig& config, int nj);
// The standing state [q; v] of the config's standing pose, in the model's joint order.
Eigen::VectorXd standingState(const DaemonConfig& config, const dynamics::Model& model);
// The foothold planner of the config: hips where the standing pose puts the feet, the gaits'
// body height, capture gain and step limit.
FootholdConfig footholdConfig(const DaemonConfig& config, const dynamics::Model& model);

class MpcPlanner {
 public:
  // Builds the problem and the solver (allocates). Throws std::invalid_argument when the
  // horizon does not fit a Policy (knots > kMaxKnots).
  MpcPlanner(std::shared_ptr<const dynamics::Model> model, const DaemonConfig& config);

  // Plans from `estimate` under `command` and fills `out`. Returns false (and leaves `out`
  // unpublishable: n = 0) when the estimate or the solution has non-finite numbers or the
  // solver produced no usable gains; the next plan then starts cold.
  bool plan(const EstimateSnapshot& estimate, const dds::CommandSnapshot& command, Policy& out);

  // Forgets the warm start and the gait phase (the MPC stopped driving).
  void reset();

  const PlanStats& stats() const { return stats_; }
  const GaitScheduler& scheduler() const { return scheduler_; }
  const solver::LocomotionProblem& problem() const { return *problem_; }
  const solver::SolverFDDP& solver() const { return *solver_; }
  const solver::SolverProxDDP* proxddp() const { return proxddp_; }  // null unless proxddp
  // Knots the multipliers have been shifted by since the last cold start (ProxDDP).
  long multiplierShiftTotal() const { return multiplier_shift_total_; }
  int knots() const { return knots_; }
  double dt() const { return knot_dt_; }  // the newest plan's knot spacing

 private:
  GaitType wantedGait(const EstimateSnapshot& estimate, const dds::CommandSnapshot& command) const;
  void applyCommandedTiming(GaitType gait, const dds::GaitParameters& params);
  // The rate-limited command plus the velocity trim, which integrates the estimated shortfall.
  Eigen::Vector3d trimmedCommand(const Eigen::Vector3d& command, bool locomoting, double elapsed);
  void resetMultipliers();  // ProxDDP's, and the shift's bookkeeping
  void planFootholds(const Eigen::Vector3d& velocity_cmd, solver::LocomotionCommand& lc) const;

  std::shared_ptr<const dynamics::Model> model_;
  int knots_;
  double dt_;             // solver.dt: the finest knot spacing
  double knot_dt_ = 0.0;  // the spacing in use (horizonKnotDt of the gait being executed)
  int iterations_;
  GaitType default_gait_;
  std::unique_ptr<solver::LocomotionProblem> problem_;
  std::unique_ptr<solver::SolverFDDP> solver_;
  solver::SolverProxDDP* proxddp_ = nullptr;  // solver_ when solver.method is proxddp
  double multiplier_shift_carry_ = 0.0;       // the fraction of a knot not shifted yet
  long multiplier_shift_total_ = 0;
  std::unique_ptr<solver::SolutionShifter> shifter_;
  solver::TimedSolution previous_, shifted_;
  bool have_previous_ = false;
  StuckWarmStart stuck_;
  std::array<Gait, kNumGaitTypes> gaits_;
  GaitScheduler scheduler_;
  CommandRateLimiter limiter_;
  FootholdPlanner footholds_;
  std::array<double, kNumGaitTypes> max_speed_;          // m/s, gaits.<gait>.max_speed
  std::array<double, kNumGaitTypes> step_height_scale_;  // gaits.<gait>.step_height_scale
  double trim_gain_, trim_limit_;
  Eigen::Vector2d trim_ = Eigen::Vector2d::Zero();  // heading-frame vx, vy added to the command
  std::int64_t last_t_ns_ = 0;
  std::array<ContactMask, kMaxKnots> schedule_{};
  std::array<solver::StanceMask, kMaxKnots> stance_{};
  Eigen::VectorXd x0_;
  PlanStats stats_;
};

}  // namespace quadmpc::daemon
