#include "quadmpc/solver/cost.hpp"

#include <stdexcept>

namespace quadmpc::solver {

CostData::CostData(const CostModelResidual& model, DataCollectorAbstract* shared)
    : Lx(Eigen::VectorXd::Zero(model.state().ndx())),
      Lu(Eigen::VectorXd::Zero(model.nu())),
      Lxx(Eigen::MatrixXd::Zero(model.state().ndx(), model.state().ndx())),
      Luu(Eigen::MatrixXd::Zero(model.nu(), model.nu())),
      Lxu(Eigen::MatrixXd::Zero(model.state().ndx(), model.nu())),
      residual(model.residual().createData(shared)),
      activation(model.activation().createData()),
      ArrRx(Eigen::MatrixXd::Zero(model.residual().nr(), model.state().ndx())),
      ArrRu(Eigen::MatrixXd::Zero(model.residual().nr(), model.nu())),
      support(model.residual().derivativeSupport()) {}

CostModelResidual::CostModelResidual(std::shared_ptr<ResidualModelAbstract> residual,
                                     std::shared_ptr<ActivationModelAbstract> activation)
    : residual_(std::move(residual)), activation_(std::move(activation)) {
  if (!residual_ || !activation_) throw std::invalid_argument("Cost: null residual/activation");
  if (residual_->nr() != activation_->nr()) {
    throw std::invalid_argument("Cost: residual and activation sizes differ");
  }
}

CostModelResidual::CostModelResidual(std::shared_ptr<ResidualModelAbstract> residual)
    : CostModelResidual(residual, std::make_shared<ActivationQuad>(residual ? residual->nr() : 1)) {
}

void CostModelResidual::calc(CostData& data, ConstVectorRef x, ConstVectorRef u) const {
  residual_->calc(*data.residual, x, u);
  activation_->calc(*data.activation, data.residual->r);
  data.cost = data.activation->a;
}

void CostModelResidual::calcDiff(CostData& data, ConstVectorRef x, ConstVectorRef u) const {
  residual_->calcDiff(*data.residual, x, u);
  activation_->calcDiff(*data.activation, data.residual->r);
  residual_->gaussNewton(*data.residual, *data.activation, data);
}

std::unique_ptr<CostData> CostModelResidual::createData(DataCollectorAbstract* shared) const {
  return std::make_unique<CostData>(*this, shared);
}

}  // namespace quadmpc::solver
