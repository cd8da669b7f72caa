#include "ipopt_run.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <cstdlib>

namespace quadmpc::solver::test {

IpoptOutcome solveWithIpopt(const Ipopt::SmartPtr<ShootingNlp>& nlp,
                            const IpoptSettings& settings) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  Ipopt::OptionsList& o = *app->Options();
  o.SetNumericValue("tol", settings.tol);
  o.SetNumericValue("constr_viol_tol", settings.tol);
  o.SetNumericValue("dual_inf_tol", settings.tol);
  o.SetNumericValue("compl_inf_tol", settings.tol);
  // Only the real convergence test: no "acceptable" early exit.
  o.SetIntegerValue("acceptable_iter", 0);
  o.SetIntegerValue("max_iter", settings.max_iter);
  // QUADMPC_IPOPT_PRINT_LEVEL overrides the settings' (Ipopt's iteration log, for a failing case).
  const char* level = std::getenv("QUADMPC_IPOPT_PRINT_LEVEL");
  o.SetIntegerValue("print_level", level != nullptr ? std::atoi(level) : settings.print_level);
  // Bounds exactly as given (Ipopt relaxes them by 1e-8 by default) and tolerances on the
  // unscaled problem, which is what ProxDDP's numbers are compared with.
  o.SetNumericValue("bound_relax_factor", 0.0);
  o.SetStringValue("nlp_scaling_method", "none");
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetStringValue("sb", "yes");  // no banner
  if (nlp->hessian() == ShootingNlp::Hessian::kCost) {
    o.SetStringValue("hessian_approximation", "exact");
  } else {
    o.SetStringValue("hessian_approximation", "limited-memory");
    o.SetIntegerValue("limited_memory_max_history", settings.lbfgs_history);
  }
  IpoptOutcome out;
  if (app->Initialize() != Ipopt::Solve_Succeeded) return out;
  for (int run = 0;; ++run) {
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    out.status = status;
    out.solved = status == Ipopt::Solve_Succeeded;
    ++out.runs;
    if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
      out.iterations += stats->IterationCount();
      out.seconds += stats->TotalWallclockTime();
    }
    if (!out.solved || run >= settings.recentres || !nlp->manifold()) break;
    nlp->recentre();
    // From the solution's primal and dual point, with the barrier where it ended.
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-9);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
    o.SetNumericValue("mu_init", 1e-9);
  }
  return out;
}

}  // namespace quadmpc::solver::test
