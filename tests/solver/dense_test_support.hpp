#pragma once
// Random dense operands and the error measure of the solver's dense-kernel tests.
#include <Eigen/Core>
#include <algorithm>
#include <random>

namespace quadmpc::solver::test {

inline Eigen::MatrixXd random(int rows, int cols, std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  return Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return uni(rng); });
}

// Largest entry error relative to the reference's largest entry (at least 1).
inline double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

}  // namespace quadmpc::solver::test
