// SolverProxDDP against Ipopt on the q12 robot's constrained trot (trot_problem.hpp): the
// free-flyer state is a manifold (quaternion), so Ipopt works on tangent increments around a
// reference that is re-centred once on its first solution. Costs, states, controls and contact
// forces must agree.
#include <gtest/gtest.h>

#include <cstdio>

#include "crosscheck.hpp"
#include "quadmpc/solver/integrated_euler.hpp"
#include "trot_problem.hpp"

namespace quadmpc::solver::test {
namespace {

// The contact forces along a trajectory (the knots' λ after a calc, stacked per knot).
std::vector<Eigen::VectorXd> contactForces(ShootingProblem& problem,
                                           const std::vector<Eigen::VectorXd>& xs,
                                           const std::vector<Eigen::VectorXd>& us) {
  problem.calc(xs, us);
  std::vector<Eigen::VectorXd> forces;
  for (int k = 0; k < problem.T(); ++k) {
    const auto& euler = dynamic_cast<const IntegratedActionDataEuler&>(problem.runningData(k));
    const auto& contact =
        dynamic_cast<const DifferentialActionDataContactFwdDynamics&>(*euler.differential);
    forces.emplace_back(contact.multibody.lambda);
  }
  return forces;
}

TEST(IpoptCrossCheckTrot, Q12TrotAgrees) {
  TrotProblem p = q12Trot();
  const auto& problem = p.loco->problem();
  SolverProxDDP prox(problem);
  prox.primal_tolerance = 1e-9;
  prox.dual_tolerance = 1e-7;
  prox.resetMultipliers();
  ASSERT_TRUE(prox.solve(p.xs, p.us, 500)) << "ProxDDP: " << prox.iterations() << " iterations";
  const Solution reference = solutionOf(prox);
  const auto reference_forces = contactForces(*problem, reference.xs, reference.us);

  Ipopt::SmartPtr<ShootingNlp> nlp =
      new ShootingNlp(problem, p.xs, p.us, ShootingNlp::Hessian::kCost);
  IpoptSettings settings;
  settings.max_iter = 5000;
  const IpoptOutcome ipopt = solveWithIpopt(nlp, settings);
  ASSERT_TRUE(ipopt.solved) << "Ipopt status " << ipopt.status << " after " << ipopt.iterations;
  const Solution other = solutionOf(*nlp);
  const Agreement a = compare(problem->state(), other, reference);
  const auto forces = contactForces(*problem, other.xs, other.us);
  double force_error = 0.0;
  for (std::size_t k = 0; k < forces.size(); ++k) {
    ASSERT_EQ(forces[k].size(), reference_forces[k].size());
    if (forces[k].size() == 0) continue;
    force_error =
        std::max(force_error, (forces[k] - reference_forces[k]).lpNorm<Eigen::Infinity>() /
                                  std::max(1.0, reference_forces[k].lpNorm<Eigen::Infinity>()));
  }
  // The constraints must bind somewhere for the check to mean anything (here: friction-cone
  // facets of the stance feet and torque limits).
  int active = 0, rows = 0;
  for (const Eigen::VectorXd& y : reference.multipliers) {
    rows += static_cast<int>(y.size());
    active += static_cast<int>((y.array().abs() > 1e-6).count());
  }
  std::printf(
      "trot: ProxDDP %d iterations, Ipopt %d (%d runs); %d of %d constraint rows active; cost "
      "%.3g, xs %.3g, us %.3g, forces %.3g, y %.3g\n",
      prox.iterations(), ipopt.iterations, ipopt.runs, active, rows, a.cost, a.xs, a.us,
      force_error, a.multipliers);
  EXPECT_GT(active, 0);
  EXPECT_LT(prox.primalInfeasibility(), 1e-9);
  EXPECT_LT(a.multipliers, 1e-4);
  EXPECT_LT(a.cost, 1e-6);
  EXPECT_LT(a.xs, 1e-4);
  EXPECT_LT(a.us, 1e-4);
  EXPECT_LT(force_error, 1e-4);
}

}  // namespace
}  // namespace quadmpc::solver::test
