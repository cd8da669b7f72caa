// SolverProxDDP against Ipopt on a small nonlinear constrained problem (constrained_cart.hpp:
// a control box, an inequality row and a terminal equality, nonlinear dynamics). Ipopt runs the
// limited-memory Hessian from a rest guess; both solutions must agree and the limits bind.
#include <gtest/gtest.h>

#include <cstdio>

#include "constrained_cart.hpp"
#include "crosscheck.hpp"

namespace quadmpc::solver::test {
namespace {

TEST(IpoptCrossCheckNonlinear, ConstrainedCartAgrees) {
  const ConstrainedCartOptions options;
  auto problem = constrainedCartProblem(options);
  SolverProxDDP prox(problem);
  prox.primal_tolerance = 1e-10;
  prox.dual_tolerance = 1e-8;
  prox.resetMultipliers();
  std::vector<Eigen::VectorXd> xs, us;
  restGuess(*problem, xs, us);
  ASSERT_TRUE(prox.solve(xs, us, 500)) << "ProxDDP: " << prox.iterations() << " iterations";
  const Solution reference = solutionOf(prox);

  Ipopt::SmartPtr<ShootingNlp> nlp =
      new ShootingNlp(problem, xs, us, ShootingNlp::Hessian::kLimitedMemory);
  const IpoptOutcome ipopt = solveWithIpopt(nlp);
  ASSERT_TRUE(ipopt.solved) << "Ipopt status " << ipopt.status;
  const Agreement a = compare(problem->state(), solutionOf(*nlp), reference);
  std::printf("cart: ProxDDP %d iterations, Ipopt %d; cost %.3g, xs %.3g, us %.3g, y %.3g\n",
              prox.iterations(), ipopt.iterations, a.cost, a.xs, a.us, a.multipliers);
  EXPECT_LT(a.cost, 1e-6);
  EXPECT_LT(a.xs, 1e-4);
  EXPECT_LT(a.us, 1e-4);
  EXPECT_LT(a.multipliers, 1e-4);

  // The problem must exercise its constraints: the box and the speed limit are active.
  int u_at_limit = 0, v_at_limit = 0;
  for (int k = 0; k < options.T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    if (std::abs(reference.us[K][0]) > options.u_max - 1e-6) ++u_at_limit;
    if (reference.xs[K][1] > options.v_max - 1e-6) ++v_at_limit;
  }
  EXPECT_GT(u_at_limit, 0);
  EXPECT_GT(v_at_limit, 0);
  EXPECT_NEAR(reference.xs.back()[0], 1.0, 1e-8);
}

}  // namespace
}  // namespace quadmpc::solver::test
