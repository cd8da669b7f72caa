#include "quadmpc/solver/residual_linear.hpp"

#include <stdexcept>

namespace quadmpc::solver {

ResidualLinear::ResidualLinear(std::shared_ptr<const StateAbstract> state, Eigen::MatrixXd C,
                               Eigen::MatrixXd D, Eigen::VectorXd d)
    : ResidualModelAbstract(std::move(state), static_cast<int>(d.size()),
                            static_cast<int>(D.cols())),
      C_(std::move(C)),
      D_(std::move(D)),
      d_(std::move(d)) {
  const auto nr = d_.size();
  if (this->state().nx() != this->state().ndx()) {
    throw std::invalid_argument("ResidualLinear: the state must be Euclidean (nx = ndx)");
  }
  if (nr == 0 || C_.rows() != nr || D_.rows() != nr || C_.cols() != this->state().nx()) {
    throw std::invalid_argument("ResidualLinear: C, D and d sizes disagree");
  }
}

std::unique_ptr<ResidualData> ResidualLinear::createData(DataCollectorAbstract* shared) const {
  auto data = ResidualModelAbstract::createData(shared);
  data->Rx = C_;
  data->Ru = D_;
  return data;
}

void ResidualLinear::calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const {
  data.r = d_;
  data.r.noalias() += C_ * x;
  if (D_.cols() > 0) data.r.noalias() += D_ * u;
}

void ResidualLinear::calcDiff(ResidualData&, ConstVectorRef, ConstVectorRef) const {}

}  // namespace quadmpc::solver
