#pragma once
// A cost term l(x, u) = a(r(x, u)): activation composed with a residual, with the Gauss-Newton
// Hessian (residual curvature dropped), as in Crocoddyl's CostModelResidual.
#include <memory>

#include "quadmpc/solver/activation.hpp"
#include "quadmpc/solver/residual.hpp"

namespace quadmpc::solver {

class CostModelResidual;

struct CostData {
  CostData(const CostModelResidual& model, DataCollectorAbstract* shared);
  double cost = 0.0;
  Eigen::VectorXd Lx, Lu;
  Eigen::MatrixXd Lxx, Luu, Lxu;
  std::unique_ptr<ResidualData> residual;
  std::unique_ptr<ActivationData> activation;
  Eigen::MatrixXd ArrRx;      // nr × ndx: diag(Arr)·Rx
  Eigen::MatrixXd ArrRu;      // nr × nu
  DerivativeSupport support;  // the residual's: where Lx … Lxu can be nonzero
};

class CostModelResidual {
 public:
  CostModelResidual(std::shared_ptr<ResidualModelAbstract> residual,
                    std::shared_ptr<ActivationModelAbstract> activation);
  // Quadratic activation ½‖r‖².
  explicit CostModelResidual(std::shared_ptr<ResidualModelAbstract> residual);

  void calc(CostData& data, ConstVectorRef x, ConstVectorRef u) const;
  void calcDiff(CostData& data, ConstVectorRef x, ConstVectorRef u) const;
  std::unique_ptr<CostData> createData(DataCollectorAbstract* shared) const;

  ResidualModelAbstract& residual() const { return *residual_; }
  ActivationModelAbstract& activation() const { return *activation_; }
  int nu() const { return residual_->nu(); }
  const StateAbstract& state() const { return residual_->state(); }

 private:
  std::shared_ptr<ResidualModelAbstract> residual_;
  std::shared_ptr<ActivationModelAbstract> activation_;
};

}  // namespace quadmpc::solver
