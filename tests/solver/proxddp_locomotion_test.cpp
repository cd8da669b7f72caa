// ProxDDP on the q12 trot with a slippery floor (friction 0.3, an 8-facet pyramid), joint
// position and velocity limits, the torque box and swing clearance as constraints: FDDP, which
// sees them as penalties, leaves the contact forces outside the cone; ProxDDP converges onto it.
#include <gtest/gtest.h>

#include <cstdio>

#include "alloc_counter.hpp"
#include "multibody_test_support.hpp"
#include "proxddp_history.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"

namespace quadmpc::solver::test {
namespace {

LocomotionSettings slipperySettings(int knots) {
  LocomotionSettings s = q12Settings(knots);
  s.mu = 0.3;
  s.cone_facets = 8;
  s.min_normal_force = 1.0;
  s.torque_limits = true;
  s.velocity_limits = true;
  s.swing_clearance = true;
  return s;
}

// The worst friction-cone excess over the horizon relative to the foot's normal force
// (max facet row / λz), and the worst violation of every other constraint (absolute).
struct Violations {
  double cone_relative = 0.0;
  double others = 0.0;
};

Violations violations(const LocomotionProblem& loco) {
  Violations v;
  const ShootingProblem& problem = *loco.problem();
  for (int k = 0; k < problem.T(); ++k) {
    const CostSum& costs = loco.knot(k).costs();
    const auto& data = static_cast<const IntegratedActionDataEuler&>(problem.runningData(k));
    const auto& terms =
        static_cast<const DifferentialActionDataContactFwdDynamics&>(*data.differential)
            .costs->terms;
    for (int i = 0; i < costs.size(); ++i) {
      const CostSum::Term& term = costs.term(i);
      if (!term.constraint || !term.active) continue;
      const auto& c =
          static_cast<const ConstraintData&>(*terms[static_cast<std::size_t>(i)]->activation);
      if (term.name.rfind("cone_", 0) == 0) {
        const Eigen::VectorXd& r = terms[static_cast<std::size_t>(i)]->residual->r;
        const double normal = -r[r.size() - 1];
        const double facet = r.head(r.size() - 1).maxCoeff();
        v.cone_relative = std::max(v.cone_relative, std::max(facet, 0.0) / std::max(normal, 1e-9));
        v.others = std::max(v.others, std::max(0.0, r[r.size() - 1] + 1.0));  // λz ≥ f_min
      } else {
        v.others = std::max(v.others, c.violation);
      }
    }
  }
  return v;
}

// A static walk: one foot at a time (RH, RF, LH, LF), 10 knots a swing between 3-knot stances
// on all feet.
std::vector<StanceMask> walkSchedule() {
  std::vector<StanceMask> s;
  auto add = [&](StanceMask m, int n) {
    for (int i = 0; i < n; ++i) s.push_back(m);
  };
  add(kAll, 3);
  for (int foot : {3, 1, 2, 0}) {
    add(static_cast<StanceMask>(kAll & ~(1 << foot)), 10);
    add(kAll, 3);
  }
  return s;
}

// FDDP on the penalties against ProxDDP, cold and warm one knot later, on one gait's horizon.
void slipperyFloor(const char* gait, const std::vector<StanceMask>& schedule,
                   const LocomotionCommand& cmd) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  const int T = static_cast<int>(schedule.size());

  // FDDP on the penalties.
  LocomotionProblem penalized(model, x0, slipperySettings(T));
  penalized.update(x0, schedule, cmd);
  std::vector<Eigen::VectorXd> xs, us;
  penalized.standingGuess(x0, xs, us);
  SolverFDDP fddp(penalized.problem());
  fddp.th_stop = 1e-6;
  fddp.solve(xs, us, 100);
  penalized.problem()->calc(fddp.xs(), fddp.us());
  const Violations with_penalty = violations(penalized);
  std::printf("FDDP on the penalties: %d iterations, stop %.3g\n", fddp.iterations(), fddp.stop());

  // ProxDDP, cold.
  LocomotionProblem constrained(model, x0, slipperySettings(T));
  constrained.update(x0, schedule, cmd);
  SolverProxDDP prox(constrained.problem());
  prox.primal_tolerance = 1e-5;  // N and rad: far below 1e-4 of a normal force of 20–60 N
  prox.dual_tolerance = 1e-2;
  const bool converged = prox.solve(xs, us, 200);
  const int cold_iterations = prox.iterations();
  constrained.problem()->calc(prox.xs(), prox.us());
  const Violations hard = violations(constrained);
  std::printf(
      "%s, friction 0.3: FDDP (penalty) cone excess %.3g of the normal force, other "
      "violations %.3g; ProxDDP cold %s in %d iterations (mu %.1e): cone %.3g, others %.3g\n",
      gait, with_penalty.cone_relative, with_penalty.others, converged ? "converged" : "stopped",
      cold_iterations, prox.mu(), hard.cone_relative, hard.others);
  EXPECT_GT(with_penalty.cone_relative, 1e-3) << "the penalty should let the forces slip out";
  ASSERT_TRUE(converged) << prox.iterations() << " iterations, violation "
                         << prox.primalInfeasibility() << ", dual " << prox.dualInfeasibility()
                         << history(prox);
  EXPECT_LE(hard.cone_relative, 1e-4);
  EXPECT_LE(hard.others, 1e-4);
  EXPECT_LT(prox.gapNorm(), 1e-8);

  // Warm: the MPC's next solve, one knot later, from the shifted primal and dual solution.
  std::vector<Eigen::VectorXd> xs_warm(prox.xs().begin() + 1, prox.xs().end());
  xs_warm.push_back(prox.xs().back());
  std::vector<Eigen::VectorXd> us_warm(prox.us().begin() + 1, prox.us().end());
  us_warm.push_back(prox.us().back());
  std::vector<StanceMask> shifted(schedule.begin() + 1, schedule.end());
  shifted.push_back(kAll);
  constrained.update(prox.xs()[1], shifted, cmd);
  prox.shiftMultipliers(1);
  ASSERT_TRUE(prox.solve(xs_warm, us_warm, 200));
  std::printf("  warm start one knot later: converged in %d iterations (cold: %d)\n",
              prox.iterations(), cold_iterations);
  EXPECT_LT(prox.iterations(), cold_iterations);
  constrained.problem()->calc(prox.xs(), prox.us());
  EXPECT_LE(violations(constrained).cone_relative, 1e-4);
}

// Forward and turning together, at q12's standing height with 5 cm steps.
LocomotionCommand forwardAndTurning(double vx, double yaw_rate) {
  LocomotionCommand cmd;
  cmd.vx = vx;
  cmd.yaw_rate = yaw_rate;
  cmd.body_height = 0.2848;
  cmd.step_height = 0.05;
  return cmd;
}

TEST(ProxDdpLocomotion, TrotOnASlipperyFloorStaysInTheCone) {
  slipperyFloor("trot", trotSchedule(), forwardAndTurning(0.4, 0.4));
}

TEST(ProxDdpLocomotion, WalkOnASlipperyFloorStaysInTheCone) {
  slipperyFloor("walk", walkSchedule(), forwardAndTurning(0.3, 0.3));
}

TEST(ProxDdpLocomotion, MpcSolvesDoNotAllocate) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  const auto schedule = trotSchedule();
  LocomotionProblem loco(model, x0, slipperySettings(static_cast<int>(schedule.size())));
  LocomotionCommand cmd;
  cmd.vx = 0.2;
  loco.update(x0, schedule, cmd);
  std::vector<Eigen::VectorXd> xs, us;
  loco.standingGuess(x0, xs, us);
  SolverProxDDP solver(loco.problem());
  solver.update_multipliers_at_exit = true;
  solver.solve(xs, us, 2);
  std::vector<StanceMask> shifted(schedule.begin() + 2, schedule.end());
  shifted.push_back(kAll);
  shifted.push_back(kAll);
  quadmpc::test::AllocationScope scope;
  loco.setFriction(0.5);
  EXPECT_EQ(scope.allocations(), 0u);
  loco.update(solver.xs()[1], shifted, cmd);
  EXPECT_EQ(scope.allocations(), 0u);
  solver.shiftMultipliers(2);
  EXPECT_EQ(scope.allocations(), 0u);
  solver.solveInPlace(2);
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace quadmpc::solver::test
