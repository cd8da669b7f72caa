#pragma once
// Eigen reference aliases used across the solver's interfaces. Ref lets callers pass vectors,
// matrices and contiguous blocks of preallocated storage without copies or heap allocation.
#include <Eigen/Core>

namespace quadmpc::solver {

using VectorRef = Eigen::Ref<Eigen::VectorXd>;
using ConstVectorRef = const Eigen::Ref<const Eigen::VectorXd>&;
using MatrixRef = Eigen::Ref<Eigen::MatrixXd>;
using ConstMatrixRef = const Eigen::Ref<const Eigen::MatrixXd>&;
using RowMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Which Jacobians of a two-argument state operation to compute.
enum class Jacobian { kFirst, kSecond, kBoth };

}  // namespace quadmpc::solver
