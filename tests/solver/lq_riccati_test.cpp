// A linear-quadratic problem is solved in one iteration by FDDP and DDP, and matches a
// discrete-time Riccati recursion written out here independently of the solver.
#include <gtest/gtest.h>

#include "quadmpc/solver/solver_fddp.hpp"
#include "solver_test_models.hpp"

namespace quadmpc::solver::test {
namespace {

struct RiccatiSolution {
  std::vector<Eigen::VectorXd> xs, us;
  std::vector<Eigen::MatrixXd> gains;  // u = −G·x − g
  double cost = 0.0;
};

// V_k(x) = ½xᵀP x + pᵀx, backwards from the terminal cost; then the closed-loop rollout.
RiccatiSolution riccati(const std::vector<LinearQuadraticTerms>& knots, const Eigen::VectorXd& x0) {
  const std::size_t T = knots.size() - 1;
  Eigen::MatrixXd P = knots[T].Q;
  Eigen::VectorXd p = knots[T].q;
  std::vector<Eigen::MatrixXd> G(T);
  std::vector<Eigen::VectorXd> g(T);
  for (std::size_t k = T; k-- > 0;) {
    const auto& t = knots[k];
    const Eigen::VectorXd Pc_p = P * t.c + p;
    const Eigen::MatrixXd Hxx = t.Q + t.A.transpose() * P * t.A;
    const Eigen::MatrixXd Huu = t.R + t.B.transpose() * P * t.B;
    const Eigen::MatrixXd Hux = t.N.transpose() + t.B.transpose() * P * t.A;
    const Eigen::VectorXd hx = t.q + t.A.transpose() * Pc_p;
    const Eigen::VectorXd hu = t.r + t.B.transpose() * Pc_p;
    const Eigen::MatrixXd Huu_inv = Huu.inverse();
    G[k] = Huu_inv * Hux;
    g[k] = Huu_inv * hu;
    P = Hxx - Hux.transpose() * G[k];
    p = hx - Hux.transpose() * g[k];
  }
  RiccatiSolution s;
  s.xs.push_back(x0);
  for (std::size_t k = 0; k < T; ++k) {
    const auto& t = knots[k];
    const Eigen::VectorXd x = s.xs.back();
    const Eigen::VectorXd u = -G[k] * x - g[k];
    s.us.push_back(u);
    s.cost +=
        0.5 * x.dot(t.Q * x) + 0.5 * u.dot(t.R * u) + x.dot(t.N * u) + t.q.dot(x) + t.r.dot(u);
    s.xs.push_back(t.A * x + t.B * u + t.c);
  }
  const Eigen::VectorXd& xT = s.xs.back();
  s.cost += 0.5 * xT.dot(knots[T].Q * xT) + knots[T].q.dot(xT);
  s.gains = G;
  return s;
}

void expectMatchesRiccati(const SolverDDP& solver, const RiccatiSolution& ref) {
  const double tol = 1e-7;
  for (std::size_t k = 0; k < ref.xs.size(); ++k) {
    EXPECT_LT((solver.xs()[k] - ref.xs[k]).lpNorm<Eigen::Infinity>(), tol) << "state " << k;
  }
  for (std::size_t k = 0; k < ref.us.size(); ++k) {
    EXPECT_LT((solver.us()[k] - ref.us[k]).lpNorm<Eigen::Infinity>(), tol) << "control " << k;
    // Crocoddyl's K (u = ū − K·δx) is the Riccati gain G (the regularization 1e-9 is below tol).
    EXPECT_LT((solver.K()[k] - ref.gains[k]).lpNorm<Eigen::Infinity>(), 1e-6) << "gain " << k;
  }
  EXPECT_NEAR(solver.cost(), ref.cost, 1e-7 * std::max(1.0, std::abs(ref.cost)));
}

TEST(SolverLQ, FddpSolvesInOneIterationFromAnInfeasibleGuess) {
  std::mt19937 rng(7);
  std::vector<LinearQuadraticTerms> knots;
  auto problem = randomLQProblem(rng, 4, 2, 15, &knots);
  const auto ref = riccati(knots, problem->x0());

  SolverFDDP solver(problem);
  // Guess: every state random (large gaps), every control random.
  std::vector<Eigen::VectorXd> xs, us;
  for (int k = 0; k <= problem->T(); ++k) xs.push_back(randomVector(rng, 4, 3.0));
  for (int k = 0; k < problem->T(); ++k) us.push_back(randomVector(rng, 2, 3.0));
  solver.solve(xs, us, 1);
  EXPECT_EQ(solver.iterations(), 1);
  EXPECT_EQ(solver.stepLength(), 1.0);
  EXPECT_TRUE(solver.isFeasible());
  EXPECT_LT(solver.gapNorm(), 1e-12);
  expectMatchesRiccati(solver, ref);

  // With a second iteration the solver recognises the optimum (stopping criterion ≈ 0).
  EXPECT_TRUE(solver.solve(xs, us, 10));
  EXPECT_EQ(solver.iterations(), 2);
  EXPECT_EQ(solver.stopReason(), StopReason::kConverged);
  expectMatchesRiccati(solver, ref);
}

TEST(SolverLQ, DdpSolvesInOneIterationFromARollout) {
  std::mt19937 rng(11);
  std::vector<LinearQuadraticTerms> knots;
  auto problem = randomLQProblem(rng, 5, 3, 12, &knots);
  const auto ref = riccati(knots, problem->x0());

  SolverDDP solver(problem);
  std::vector<Eigen::VectorXd> us(12, Eigen::VectorXd::Zero(3));
  std::vector<Eigen::VectorXd> xs(13, Eigen::VectorXd::Zero(5));
  problem->rollout(us, xs);
  solver.solve(xs, us, 1, /*is_feasible=*/true);
  EXPECT_EQ(solver.iterations(), 1);
  EXPECT_EQ(solver.stepLength(), 1.0);
  expectMatchesRiccati(solver, ref);
}

// A control Hessian no regularization up to reg_max makes positive definite: the solve stops at
// the regularization limit before any step and says its gains are not usable; a solvable
// problem's are.
TEST(SolverLQ, AnUnfactorizableKnotLeavesNoUsableGains) {
  std::mt19937 rng(5);
  std::vector<LinearQuadraticTerms> knots;
  auto problem = randomLQProblem(rng, 4, 2, 10, &knots);
  SolverFDDP solver(problem);
  solver.solve({}, {}, 1);
  EXPECT_TRUE(solver.gainsValid());

  LinearQuadraticTerms concave = knots[6];
  concave.R = -10.0 * solver.reg_max * Eigen::MatrixXd::Identity(2, 2);
  concave.N.setZero();
  problem->setRunningModel(6, std::make_shared<ActionModelLQ>(concave));
  EXPECT_FALSE(solver.solve({}, {}, 1));
  EXPECT_EQ(solver.stopReason(), StopReason::kRegularizationLimit);
  EXPECT_EQ(solver.iterations(), 0);
  EXPECT_FALSE(solver.gainsValid());
}

TEST(SolverLQ, RejectsGuessesOfTheWrongSize) {
  std::mt19937 rng(3);
  auto problem = randomLQProblem(rng, 3, 1, 5);
  SolverFDDP solver(problem);
  std::vector<Eigen::VectorXd> xs(4, Eigen::VectorXd::Zero(3));  // needs 6
  EXPECT_THROW(solver.solve(xs, {}, 1), std::invalid_argument);
  std::vector<Eigen::VectorXd> xs_bad(6, Eigen::VectorXd::Zero(2));
  EXPECT_THROW(solver.solve(xs_bad, {}, 1), std::invalid_argument);
  EXPECT_THROW(solver.solve({}, {}, -1), std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::solver::test
