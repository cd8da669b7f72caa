// SolverProxDDP against Ipopt on the constrained LQ problems of the ProxDDP tests (equality and
// inequality rows): Ipopt solves the multiple-shooting transcription with the exact Hessian from
// a rest guess, ProxDDP from its own cold start, and the optima, costs and the rows'
// multipliers must agree.
#include <gtest/gtest.h>

#include <cstdio>

#include "constrained_lq.hpp"
#include "crosscheck.hpp"

namespace quadmpc::solver::test {
namespace {

// As in proxddp_lq_test: tight enough for 1e-8 agreement, above the 1/μ rounding floor.
void tighten(SolverProxDDP& solver) {
  solver.primal_tolerance = 1e-11;
  solver.dual_tolerance = 1e-8;
  solver.resetMultipliers();
}

void expectAgreement(const ConstrainedLQ& p, const char* what) {
  SolverProxDDP prox(p.problem);
  tighten(prox);
  ASSERT_TRUE(prox.solve({}, {}, 300)) << what << ": ProxDDP did not converge";
  const Solution reference = solutionOf(prox);

  std::vector<Eigen::VectorXd> xs, us;
  restGuess(*p.problem, xs, us);
  Ipopt::SmartPtr<ShootingNlp> nlp =
      new ShootingNlp(p.problem, xs, us, ShootingNlp::Hessian::kCost);
  const IpoptOutcome ipopt = solveWithIpopt(nlp);
  ASSERT_TRUE(ipopt.solved) << what << ": Ipopt status " << ipopt.status;
  const Agreement a = compare(p.problem->state(), solutionOf(*nlp), reference);
  std::printf("%s: ProxDDP %d iterations, Ipopt %d; cost %.3g, xs %.3g, us %.3g, y %.3g\n", what,
              prox.iterations(), ipopt.iterations, a.cost, a.xs, a.us, a.multipliers);
  EXPECT_LT(a.cost, 1e-8) << what;
  EXPECT_LT(a.xs, 1e-6) << what;
  EXPECT_LT(a.us, 1e-6) << what;
  EXPECT_LT(a.multipliers, 1e-6) << what;
}

TEST(IpoptCrossCheckLq, EqualityConstrainedAgrees) {
  for (unsigned seed : {1u, 2u, 3u}) {
    std::mt19937 rng(seed);
    const ConstrainedLQ p = makeConstrainedLQ(rng, 6, 3, 12, 2, 2, ConstraintSet::Kind::kEquality);
    expectAgreement(p, "equality LQ");
  }
}

TEST(IpoptCrossCheckLq, InequalityConstrainedAgrees) {
  for (unsigned seed : {4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    const ConstrainedLQ p =
        makeConstrainedLQ(rng, 5, 3, 15, 4, 3, ConstraintSet::Kind::kNegativeOrthant);
    expectAgreement(p, "inequality LQ");
  }
}

}  // namespace
}  // namespace quadmpc::solver::test
