#pragma once
// A ProxDDP solve's iterations as a table, for the tests' failure messages and reports.
#include <iomanip>
#include <sstream>
#include <string>

#include "quadmpc/solver/solver_proxddp.hpp"

namespace quadmpc::solver::test {

// The solve's iterations, for failure messages.
inline std::string history(const SolverProxDDP& solver) {
  std::ostringstream out;
  out << "\n iter       cost  violation       dual        gap         mu  step  update";
  for (const ProxIterate& it : solver.log()) {
    out << "\n"
        << std::setw(5) << it.iteration << std::scientific << std::setprecision(3) << std::setw(11)
        << it.cost << std::setw(11) << it.primal_infeasibility << std::setw(11)
        << it.dual_infeasibility << std::setw(11) << it.gap_norm << std::setw(11) << it.mu
        << std::fixed << std::setprecision(3) << std::setw(6) << it.step_length
        << (it.multipliers_updated ? "  yes" : "");
  }
  return out.str();
}

}  // namespace quadmpc::solver::test
