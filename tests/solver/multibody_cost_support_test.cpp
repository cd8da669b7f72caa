// CostSum adds each term only over its residual's DerivativeSupport, and the residuals' own
// gaussNewton writes only inside it: on the walking and trot problems (state, control, CoM,
// swing, contact force, friction cone, velocity, joint-limit terms) the sums must equal the dense
// Gauss-Newton sums Σ w·[Rxᵀ·Ar, Rxᵀ·diag(Arr)·Rx, …] formed from the residual Jacobians.
#include <gtest/gtest.h>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/integrated_euler.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"

namespace quadmpc::solver::test {
namespace {

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

// Returns the number of knots checked.
int expectDenseSums(ShootingProblem& problem, const std::vector<Eigen::VectorXd>& xs,
                    const std::vector<Eigen::VectorXd>& us) {
  // Twice: the second evaluation runs on term data already written once.
  problem.calc(xs, us);
  problem.calcDiff(xs, us);
  problem.calcDiff(xs, us);
  const int ndx = problem.ndx();
  int checked = 0;
  for (int k = 0; k < problem.T(); ++k) {
    const auto* euler = dynamic_cast<const IntegratedActionModelEuler*>(&problem.runningModel(k));
    if (!euler) continue;
    const auto& knot =
        dynamic_cast<const DifferentialActionModelContactFwdDynamics&>(euler->differential());
    const auto& data = static_cast<const DifferentialActionDataContactFwdDynamics&>(
        *static_cast<IntegratedActionDataEuler&>(problem.runningData(k)).differential);
    const CostSum& costs = knot.costs();
    const int nu = costs.nu();
    Eigen::VectorXd Lx = Eigen::VectorXd::Zero(ndx), Lu = Eigen::VectorXd::Zero(nu);
    Eigen::MatrixXd Lxx = Eigen::MatrixXd::Zero(ndx, ndx), Luu = Eigen::MatrixXd::Zero(nu, nu);
    Eigen::MatrixXd Lxu = Eigen::MatrixXd::Zero(ndx, nu);
    for (int i = 0; i < costs.size(); ++i) {
      if (!costs.term(i).active) continue;
      const CostData& c = *data.costs->terms[static_cast<std::size_t>(i)];
      const ResidualData& R = *c.residual;
      const ActivationData& A = *c.activation;
      const double w = costs.term(i).weight;
      const Eigen::MatrixXd lxx = R.Rx.transpose() * A.Arr.asDiagonal() * R.Rx;
      EXPECT_LT(relative(c.Lxx, lxx), 1e-12) << "knot " << k << " " << costs.term(i).name;
      Lx += w * R.Rx.transpose() * A.Ar;
      Lu += w * R.Ru.transpose() * A.Ar;
      Lxx += w * lxx;
      Luu += w * R.Ru.transpose() * A.Arr.asDiagonal() * R.Ru;
      Lxu += w * R.Rx.transpose() * A.Arr.asDiagonal() * R.Ru;
    }
    EXPECT_LT(relative(data.costs->Lx, Lx), 1e-12) << "knot " << k;
    EXPECT_LT(relative(data.costs->Lu, Lu), 1e-12) << "knot " << k;
    EXPECT_LT(relative(data.costs->Lxx, Lxx), 1e-12) << "knot " << k;
    EXPECT_LT(relative(data.costs->Luu, Luu), 1e-12) << "knot " << k;
    EXPECT_LT(relative(data.costs->Lxu, Lxu), 1e-12) << "knot " << k;
    // The knot's derivatives are the sums times dt everywhere, though the Euler step scales only
    // where the sums can be nonzero.
    const ActionDataAbstract& knot_data = problem.runningData(k);
    const double dt = euler->dt();
    EXPECT_TRUE(knot_data.Lx == Eigen::VectorXd(data.costs->Lx * dt)) << "knot " << k;
    EXPECT_TRUE(knot_data.Lu == Eigen::VectorXd(data.costs->Lu * dt)) << "knot " << k;
    EXPECT_TRUE(knot_data.Lxx == Eigen::MatrixXd(data.costs->Lxx * dt)) << "knot " << k;
    EXPECT_TRUE(knot_data.Luu == Eigen::MatrixXd(data.costs->Luu * dt)) << "knot " << k;
    EXPECT_TRUE(knot_data.Lxu == Eigen::MatrixXd(data.costs->Lxu * dt)) << "knot " << k;
    ++checked;
  }
  return checked;
}

WalkingBenchmark q12Walk() {
  WalkingBenchmarkOptions options;
  options.feet = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  return buildWalkingBenchmark(q12Model(), q12StandingState(*q12Model()), options);
}

// Random states for every knot, away from the standing pose, where the swing and CoM terms have
// nonzero residuals.
std::vector<Eigen::VectorXd> randomStates(const WalkingBenchmark& walk, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> xs = walk.xs;
  for (auto& x : xs) x = randomState(*q12Model(), rng, 0.5);
  return xs;
}

TEST(SolverCostSupport, WalkingBenchmarkSumsEqualTheDenseSums) {
  const auto walk = q12Walk();
  const std::vector<Eigen::VectorXd> xs = randomStates(walk, 3);
  EXPECT_EQ(expectDenseSums(*walk.problem, walk.xs, walk.us), walk.problem->T() - 3);
  EXPECT_EQ(expectDenseSums(*walk.problem, xs, walk.us), walk.problem->T() - 3);
}

// The sums are zeroed only where the previous evaluation wrote: switching terms off (here every
// other one, then all but the first) must leave nothing of them behind.
TEST(SolverCostSupport, DeactivatedTermsLeaveNothingBehind) {
  const auto walk = q12Walk();
  const std::vector<Eigen::VectorXd> xs = randomStates(walk, 5);
  auto& problem = *walk.problem;
  EXPECT_EQ(expectDenseSums(problem, xs, walk.us), problem.T() - 3);
  auto forEachCostSum = [&](auto&& f) {
    for (int k = 0; k < problem.T(); ++k) {
      const auto* euler = dynamic_cast<const IntegratedActionModelEuler*>(&problem.runningModel(k));
      if (!euler) continue;
      const auto& knot =
          dynamic_cast<const DifferentialActionModelContactFwdDynamics&>(euler->differential());
      f(knot.costs());
    }
  };
  forEachCostSum([](CostSum& sum) {
    for (int i = 1; i < sum.size(); i += 2) sum.term(i).active = false;
  });
  EXPECT_EQ(expectDenseSums(problem, xs, walk.us), problem.T() - 3);
  forEachCostSum([](CostSum& sum) {
    for (int i = 1; i < sum.size(); ++i) sum.term(i).active = false;
  });
  EXPECT_EQ(expectDenseSums(problem, xs, walk.us), problem.T() - 3);
}

TEST(SolverCostSupport, TrotProblemSumsEqualTheDenseSums) {
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  std::vector<StanceMask> stance(8, 0b1111);
  for (int k = 2; k < 6; ++k) stance[static_cast<std::size_t>(k)] = 0b1001;
  LocomotionSettings settings;
  settings.feet = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  settings.knots = static_cast<int>(stance.size());
  LocomotionProblem loco(model, x0, settings);
  LocomotionCommand cmd;
  cmd.vx = 0.2;
  cmd.body_height = x0[2];
  loco.update(x0, stance, cmd);
  std::vector<Eigen::VectorXd> xs, us;
  loco.standingGuess(x0, xs, us);
  std::mt19937 rng(4);
  for (auto& x : xs) x = randomState(*model, rng, 0.5);
  for (auto& u : us)
    u = Eigen::VectorXd::NullaryExpr(u.size(), [&] { return 5.0 * (rng() % 2 ? 1 : -1); });
  EXPECT_EQ(expectDenseSums(*loco.problem(), xs, us), loco.problem()->T());
}

}  // namespace
}  // namespace quadmpc::solver::test
