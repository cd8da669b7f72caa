// quadmpc_ipopt_bench: times SolverProxDDP and Ipopt to a converged solution of the cross-check's
// problems (the constrained LQs, the constrained cart, the q12 trot), alternating the two solvers
// over --repeats runs each from the same guess, and prints JSON: per problem and solver the
// median and minimum wall time, iterations and whether it converged, and how far apart the two
// solutions are (relative, as in the tests). Not a test: the numbers depend on the machine and
// its load.
//   quadmpc_ipopt_bench [--repeats N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "constrained_cart.hpp"
#include "constrained_lq.hpp"
#include "crosscheck.hpp"
#include "trot_problem.hpp"

namespace quadmpc::solver::test {
namespace {

struct Case {
  std::string name;
  std::shared_ptr<ShootingProblem> problem;
  std::vector<Eigen::VectorXd> xs, us;  // the guess both start from (empty: ProxDDP's default)
  double primal_tolerance, dual_tolerance;
  ShootingNlp::Hessian hessian;
  std::shared_ptr<void> keep;  // whatever owns the problem's models
};

struct Runs {
  std::vector<double> ms;
  int iterations = 0;
  bool converged = true;
  Solution last;  // of the last run
};

double milliseconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

void timeProx(const Case& c, SolverProxDDP& prox, Runs& runs) {
  prox.primal_tolerance = c.primal_tolerance;
  prox.dual_tolerance = c.dual_tolerance;
  prox.resetMultipliers();
  const auto start = std::chrono::steady_clock::now();
  const bool ok = prox.solve(c.xs, c.us, 500);
  runs.ms.push_back(milliseconds(std::chrono::steady_clock::now() - start));
  runs.iterations = prox.iterations();
  runs.converged = runs.converged && ok;
  runs.last = solutionOf(prox);
}

void timeIpopt(const Case& c, Runs& runs) {
  std::vector<Eigen::VectorXd> xs = c.xs, us = c.us;
  if (xs.empty()) restGuess(*c.problem, xs, us);
  IpoptSettings settings;
  settings.max_iter = 5000;
  // The first run is converged already; the tests' re-centred second run only confirms it.
  settings.recentres = 0;
  const auto start = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<ShootingNlp> nlp = new ShootingNlp(c.problem, xs, us, c.hessian);
  const IpoptOutcome out = solveWithIpopt(nlp, settings);
  runs.ms.push_back(milliseconds(std::chrono::steady_clock::now() - start));
  runs.iterations = out.iterations;
  runs.converged = runs.converged && out.solved;
  runs.last = solutionOf(*nlp);
}

void print(const char* solver, Runs runs, bool last) {
  std::sort(runs.ms.begin(), runs.ms.end());
  std::printf(
      "    \"%s\": {\"median_ms\": %.3f, \"min_ms\": %.3f, \"iterations\": %d, "
      "\"converged\": %s}%s\n",
      solver, runs.ms[runs.ms.size() / 2], runs.ms.front(), runs.iterations,
      runs.converged ? "true" : "false", last ? "" : ",");
}

std::vector<Case> cases() {
  std::vector<Case> out;
  std::mt19937 rng(1);
  ConstrainedLQ eq = makeConstrainedLQ(rng, 6, 3, 12, 2, 2, ConstraintSet::Kind::kEquality);
  out.push_back({"equality_lq", eq.problem, {}, {}, 1e-11, 1e-8, ShootingNlp::Hessian::kCost, {}});
  rng.seed(4);
  ConstrainedLQ in = makeConstrainedLQ(rng, 5, 3, 15, 4, 3, ConstraintSet::Kind::kNegativeOrthant);
  out.push_back(
      {"inequality_lq", in.problem, {}, {}, 1e-11, 1e-8, ShootingNlp::Hessian::kCost, {}});
  for (auto hessian : {ShootingNlp::Hessian::kLimitedMemory, ShootingNlp::Hessian::kCost}) {
    Case cart{hessian == ShootingNlp::Hessian::kCost ? "cart_gauss_newton" : "cart_lbfgs",
              constrainedCartProblem(),
              {},
              {},
              1e-10,
              1e-8,
              hessian,
              {}};
    restGuess(*cart.problem, cart.xs, cart.us);
    out.push_back(std::move(cart));
  }
  auto trot = std::make_shared<TrotProblem>(q12Trot());
  out.push_back({"q12_trot", trot->loco->problem(), trot->xs, trot->us, 1e-9, 1e-7,
                 ShootingNlp::Hessian::kCost, trot});
  return out;
}

}  // namespace
}  // namespace quadmpc::solver::test

int main(int argc, char** argv) {
  using namespace quadmpc::solver::test;
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: %s [--repeats N]\n", argv[0]);
      return 2;
    }
  }
  setenv("QUADMPC_SOURCE_DIR", QUADMPC_DEFAULT_SOURCE_DIR, 0);  // unless set
  const std::vector<Case> all = cases();
  std::printf("{\n  \"repeats\": %d,\n  \"problems\": {\n", repeats);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Case& c = all[i];
    quadmpc::solver::SolverProxDDP prox(c.problem);
    Runs prox_runs, ipopt_runs;
    for (int r = 0; r < repeats; ++r) {
      timeProx(c, prox, prox_runs);
      timeIpopt(c, ipopt_runs);
    }
    std::printf("  \"%s\": {\n", c.name.c_str());
    print("proxddp", prox_runs, false);
    print("ipopt", ipopt_runs, false);
    const Agreement a = compare(c.problem->state(), ipopt_runs.last, prox_runs.last);
    std::printf(
        "    \"difference\": {\"cost\": %.2e, \"xs\": %.2e, \"us\": %.2e, "
        "\"multipliers\": %.2e}\n",
        a.cost, a.xs, a.us, a.multipliers);
    std::printf("  }%s\n", i + 1 < all.size() ? "," : "");
  }
  std::printf("  }\n}\n");
  return 0;
}
