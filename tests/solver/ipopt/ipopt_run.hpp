#pragma once
// Runs Ipopt on a ShootingNlp with the tight options of the cross-check, re-centring the chart
// of a manifold state between runs.
#include <IpSmartPtr.hpp>

#include "shooting_nlp.hpp"

namespace quadmpc::solver::test {

struct IpoptSettings {
  double tol = 1e-10;  // Ipopt's tol, constr_viol_tol, dual_inf_tol and compl_inf_tol
  int max_iter = 3000;
  int print_level = 0;
  int lbfgs_history = 50;  // limited_memory_max_history
  // Runs after the first, each from a chart re-centred on the previous solution (warm start);
  // only where the state is a manifold (nx ≠ ndx).
  int recentres = 1;
};

struct IpoptOutcome {
  bool solved = false;  // Ipopt's Solve_Succeeded on the last run
  int status = 0;       // Ipopt::ApplicationReturnStatus of the last run
  int iterations = 0;   // over all runs
  int runs = 0;
  double seconds = 0.0;  // wall time over all runs (Ipopt's own total)
};

IpoptOutcome solveWithIpopt(const Ipopt::SmartPtr<ShootingNlp>& nlp,
                            const IpoptSettings& settings = {});

}  // namespace quadmpc::solver::test
