// The transcription's own derivatives: ShootingNlp's objective gradient and constraint Jacobian
// (assembled from the models' analytic calcDiff through Jintegrate and Jdiff) against central
// differences of its objective and constraints, at a point away from the guess, on the cart
// (Euclidean, with constraint rows) and on the q12 trot (the free-flyer manifold). A wrong chain
// rule would let Ipopt converge to another problem's optimum.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "constrained_cart.hpp"
#include "shooting_nlp.hpp"
#include "trot_problem.hpp"

namespace quadmpc::solver::test {
namespace {

struct Sizes {
  Ipopt::Index n = 0, m = 0, nnz_jac = 0, nnz_h = 0;
};

Sizes sizesOf(ShootingNlp& nlp) {
  Sizes s;
  Ipopt::TNLP::IndexStyleEnum style;
  nlp.get_nlp_info(s.n, s.m, s.nnz_jac, s.nnz_h, style);
  return s;
}

// Largest error of the analytic derivatives relative to max(1, the difference's entry size).
void expectDerivativesMatch(ShootingNlp& nlp, const Eigen::VectorXd& z, double tolerance) {
  const Sizes s = sizesOf(nlp);
  Eigen::VectorXd grad(s.n);
  ASSERT_TRUE(nlp.eval_grad_f(s.n, z.data(), true, grad.data()));
  std::vector<Ipopt::Index> rows(static_cast<std::size_t>(s.nnz_jac)),
      cols(static_cast<std::size_t>(s.nnz_jac));
  std::vector<double> values(static_cast<std::size_t>(s.nnz_jac));
  ASSERT_TRUE(
      nlp.eval_jac_g(s.n, nullptr, false, s.m, s.nnz_jac, rows.data(), cols.data(), nullptr));
  ASSERT_TRUE(nlp.eval_jac_g(s.n, z.data(), true, s.m, s.nnz_jac, nullptr, nullptr, values.data()));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(s.m, s.n);
  for (std::size_t e = 0; e < values.size(); ++e) J(rows[e], cols[e]) += values[e];

  const double h = 1e-6;
  Eigen::VectorXd numeric_grad(s.n), gp(s.m), gm(s.m);
  Eigen::MatrixXd numeric_J(s.m, s.n);
  for (Ipopt::Index i = 0; i < s.n; ++i) {
    Eigen::VectorXd zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    double fp = 0.0, fm = 0.0;
    ASSERT_TRUE(nlp.eval_f(s.n, zp.data(), true, fp));
    ASSERT_TRUE(nlp.eval_g(s.n, zp.data(), false, s.m, gp.data()));
    ASSERT_TRUE(nlp.eval_f(s.n, zm.data(), true, fm));
    ASSERT_TRUE(nlp.eval_g(s.n, zm.data(), false, s.m, gm.data()));
    numeric_grad[i] = (fp - fm) / (2.0 * h);
    numeric_J.col(i) = (gp - gm) / (2.0 * h);
  }
  const double grad_error =
      ((grad - numeric_grad).array().abs() / numeric_grad.array().abs().max(1.0)).maxCoeff();
  const double jac_error =
      ((J - numeric_J).array().abs() / numeric_J.array().abs().max(1.0)).maxCoeff();
  std::printf("%d variables, %d rows: gradient %.2g, Jacobian %.2g\n", static_cast<int>(s.n),
              static_cast<int>(s.m), grad_error, jac_error);
  EXPECT_LT(grad_error, tolerance);
  EXPECT_LT(jac_error, tolerance);
  // The structure holds every nonzero the differences find.
  Eigen::MatrixXi pattern = Eigen::MatrixXi::Zero(s.m, s.n);
  for (std::size_t e = 0; e < rows.size(); ++e) pattern(rows[e], cols[e]) = 1;
  EXPECT_EQ((numeric_J.array().abs() > 1e-8 && pattern.array() == 0).count(), 0);
}

Eigen::VectorXd perturbedPoint(ShootingNlp& nlp, unsigned seed, double scale) {
  const Sizes s = sizesOf(nlp);
  Eigen::VectorXd z(s.n);
  nlp.get_starting_point(s.n, true, z.data(), false, nullptr, nullptr, s.m, false, nullptr);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  for (Ipopt::Index i = 0; i < s.n; ++i) z[i] += u(rng);
  return z;
}

TEST(ShootingNlp, CartDerivativesMatchDifferences) {
  auto problem = constrainedCartProblem();
  std::vector<Eigen::VectorXd> xs(static_cast<std::size_t>(problem->T() + 1), problem->x0()),
      us(static_cast<std::size_t>(problem->T()), Eigen::VectorXd::Zero(1));
  Ipopt::SmartPtr<ShootingNlp> nlp =
      new ShootingNlp(problem, xs, us, ShootingNlp::Hessian::kLimitedMemory);
  expectDerivativesMatch(*nlp, perturbedPoint(*nlp, 1, 0.5), 1e-6);
}

TEST(ShootingNlp, TrotDerivativesMatchDifferencesOnTheManifold) {
  TrotProblem p = q12Trot();
  Ipopt::SmartPtr<ShootingNlp> nlp =
      new ShootingNlp(p.loco->problem(), p.xs, p.us, ShootingNlp::Hessian::kCost);
  // Increments large enough that Jintegrate is far from identity on the base rotation.
  expectDerivativesMatch(*nlp, perturbedPoint(*nlp, 2, 0.1), 1e-5);
}

}  // namespace
}  // namespace quadmpc::solver::test
