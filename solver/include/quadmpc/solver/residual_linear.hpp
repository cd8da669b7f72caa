#pragma once
// r = C·x + D·u + d on a Euclidean state (nx = ndx): the stagewise linear constraints of the
// constrained LQ problems (tests, the LQ benchmark) and any affine condition on a vector state.
#include "quadmpc/solver/residual.hpp"

namespace quadmpc::solver {

class ResidualLinear final : public ResidualModelAbstract {
 public:
  // Throws std::invalid_argument when the sizes disagree or the state is not Euclidean.
  ResidualLinear(std::shared_ptr<const StateAbstract> state, Eigen::MatrixXd C, Eigen::MatrixXd D,
                 Eigen::VectorXd d);
  // Rx = C and Ru = D are constant: set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;

  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::MatrixXd& D() const { return D_; }
  const Eigen::VectorXd& d() const { return d_; }

 private:
  Eigen::MatrixXd C_, D_;
  Eigen::VectorXd d_;
};

}  // namespace quadmpc::solver
