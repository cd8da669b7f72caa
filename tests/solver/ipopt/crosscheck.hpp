#pragma once
// One problem solved by SolverProxDDP and by Ipopt, and how far apart the two solutions are.
#include <memory>
#include <vector>

#include "ipopt_run.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"

namespace quadmpc::solver::test {

struct Solution {
  std::vector<Eigen::VectorXd> xs, us;
  std::vector<Eigen::VectorXd> multipliers;  // per knot (T + 1), KKT units
  double cost = 0.0;                         // without the constraint terms
};

// SolverProxDDP's solution (after solve) and Ipopt's (after solveWithIpopt).
Solution solutionOf(const SolverProxDDP& solver);
Solution solutionOf(const ShootingNlp& nlp);

// Largest differences, each relative to max(1, ‖reference‖∞) knot by knot; the cost relative to
// max(1, |reference|). States are compared on the manifold (x ⊖ x_ref).
struct Agreement {
  double cost = 0.0, xs = 0.0, us = 0.0, multipliers = 0.0;
};
Agreement compare(const StateAbstract& state, const Solution& a, const Solution& reference);

// A constant guess: x0 at every knot, zero controls.
void restGuess(const ShootingProblem& problem, std::vector<Eigen::VectorXd>& xs,
               std::vector<Eigen::VectorXd>& us);

}  // namespace quadmpc::solver::test
