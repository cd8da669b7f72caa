#include "quadmpc/solver/constraint_report.hpp"

#include "quadmpc/solver/activation_augmented_lagrangian.hpp"

namespace quadmpc::solver {

double maxConstraintViolation(const ShootingProblem& problem) {
  double violation = 0.0;
  for (int k = 0; k <= problem.T(); ++k) {
    const ActionDataAbstract& data =
        k < problem.T() ? problem.runningData(k) : problem.terminalData();
    for (const ConstraintData* c : data.constraints) {
      if (!(c->violation <= violation)) violation = c->violation;  // keeps an infinite one
    }
  }
  return violation;
}

}  // namespace quadmpc::solver
