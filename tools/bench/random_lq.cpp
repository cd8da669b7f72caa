#include "random_lq.hpp"

#include <random>

#include "quadmpc/solver/action_lq.hpp"
#include "quadmpc/solver/residual_linear.hpp"
#include "quadmpc/solver/state_vector.hpp"

namespace quadmpc::bench {

std::shared_ptr<solver::ShootingProblem> randomConstrainedLQ(int nx, int nu, int nc, int knots,
                                                             unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto gaussian = [&](int rows, int cols, double scale) {
    return Eigen::MatrixXd(
        Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return scale * normal(rng); }));
  };
  auto state = std::make_shared<solver::StateVector>(nx);
  const auto stage = [&](bool terminal) {
    solver::LinearQuadraticTerms t;
    t.A = Eigen::MatrixXd::Identity(nx, nx) + gaussian(nx, nx, 0.1 / std::sqrt(nx));
    t.B = gaussian(nx, nu, 1.0 / std::sqrt(nx));
    t.c = gaussian(nx, 1, 0.01);
    t.Q = Eigen::VectorXd::NullaryExpr(nx, [&] {
            return 1.0 + 0.5 * std::abs(normal(rng));
          }).asDiagonal();
    t.R = Eigen::MatrixXd::Identity(nu, nu) * 0.1;
    t.N = Eigen::MatrixXd::Zero(nx, nu);
    t.q = gaussian(nx, 1, 1.0);
    t.r = gaussian(nu, 1, 0.1);
    std::shared_ptr<solver::CostSum> rows;
    if (nc > 0) {
      rows = std::make_shared<solver::CostSum>(state, nu);
      rows->addConstraint("rows",
                          std::make_shared<solver::ResidualLinear>(
                              state, gaussian(nc, nx, 1.0),
                              terminal ? Eigen::MatrixXd::Zero(nc, nu) : gaussian(nc, nu, 1.0),
                              gaussian(nc, 1, 0.1)),
                          solver::ConstraintSet::equality(nc), 1e-2);
    }
    return std::make_shared<solver::ActionModelLQ>(t, rows);
  };
  std::vector<solver::ShootingProblem::ModelPtr> running;
  for (int k = 0; k < knots; ++k) running.push_back(stage(false));
  return std::make_shared<solver::ShootingProblem>(gaussian(nx, 1, 1.0), running, stage(true));
}

}  // namespace quadmpc::bench
