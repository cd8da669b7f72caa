#include "crosscheck.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::solver::test {

namespace {

double relative(const Eigen::VectorXd& difference, const Eigen::VectorXd& reference) {
  if (difference.size() == 0) return 0.0;
  return difference.lpNorm<Eigen::Infinity>() / std::max(1.0, reference.lpNorm<Eigen::Infinity>());
}

}  // namespace

Solution solutionOf(const SolverProxDDP& solver) {
  Solution s{solver.xs(), solver.us(), {}, solver.trueCost()};
  const int T = static_cast<int>(s.us.size());
  s.multipliers.resize(static_cast<std::size_t>(T + 1));
  for (int k = 0; k <= T; ++k) solver.multipliers(k, s.multipliers[static_cast<std::size_t>(k)]);
  return s;
}

Solution solutionOf(const ShootingNlp& nlp) {
  Solution s{nlp.xs(), nlp.us(), {}, nlp.cost()};
  for (std::size_t k = 0; k < s.xs.size(); ++k) {
    s.multipliers.push_back(nlp.multipliers(static_cast<int>(k)));
  }
  return s;
}

Agreement compare(const StateAbstract& state, const Solution& a, const Solution& reference) {
  Agreement out;
  out.cost = std::abs(a.cost - reference.cost) / std::max(1.0, std::abs(reference.cost));
  Eigen::VectorXd dx(state.ndx());
  for (std::size_t k = 0; k < reference.xs.size(); ++k) {
    state.diff(reference.xs[k], a.xs[k], dx);
    out.xs = std::max(out.xs, relative(dx, reference.xs[k]));
    out.multipliers =
        std::max(out.multipliers,
                 relative(a.multipliers[k] - reference.multipliers[k], reference.multipliers[k]));
  }
  for (std::size_t k = 0; k < reference.us.size(); ++k) {
    out.us = std::max(out.us, relative(a.us[k] - reference.us[k], reference.us[k]));
  }
  return out;
}

void restGuess(const ShootingProblem& problem, std::vector<Eigen::VectorXd>& xs,
               std::vector<Eigen::VectorXd>& us) {
  xs.assign(static_cast<std::size_t>(problem.T() + 1), problem.x0());
  us.clear();
  for (int k = 0; k < problem.T(); ++k) {
    us.push_back(Eigen::VectorXd::Zero(problem.runningModel(k).nu()));
  }
}

}  // namespace quadmpc::solver::test
