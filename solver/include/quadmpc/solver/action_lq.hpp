#pragma once
// A discrete linear-quadratic knot on a Euclidean state:
//   x⁺ = A·x + B·u + c,   l = ½xᵀQx + ½uᵀRu + xᵀNu + qᵀx + rᵀu.
// The terminal form is l = ½xᵀQx + qᵀx. Used for tests, benchmarks and as a building block.
// Optional extra terms (a CostSum on the same state, typically constraints: the constrained LQ
// problems of ProxDDP's tests and benchmark) add to the cost and its derivatives.
#include "quadmpc/solver/action.hpp"
#include "quadmpc/solver/cost_sum.hpp"

namespace quadmpc::solver {

struct LinearQuadraticTerms {
  Eigen::MatrixXd A, B;
  Eigen::VectorXd c;
  Eigen::MatrixXd Q, R, N;
  Eigen::VectorXd q, r;
};

class ActionModelLQ;

struct ActionDataLQ : ActionDataAbstract {
  explicit ActionDataLQ(const ActionModelLQ& model);
  DataCollectorAbstract shared;        // the extra terms' residuals have nothing to share
  std::unique_ptr<CostSumData> extra;  // null without extra terms
  // calc's products (not Lx, Lu: a solver may read those after a trial's calc when the line
  // search rejected the trial and the derivatives stay those of the current point).
  Eigen::VectorXd Qx_half, Ru;
};

class ActionModelLQ final : public ActionModelAbstract {
 public:
  // Throws when the dimensions of the terms (or of the extra terms) disagree.
  explicit ActionModelLQ(LinearQuadraticTerms terms, std::shared_ptr<CostSum> extra = nullptr);

  void calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calc(ActionDataAbstract& data, ConstVectorRef x) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ActionDataAbstract& data, ConstVectorRef x) const override;

  std::shared_ptr<ActionDataAbstract> createData() const override;

  const LinearQuadraticTerms& terms() const { return terms_; }
  const CostSum* extra() const { return extra_.get(); }

 private:
  void addExtra(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const;
  void addExtraDerivatives(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const;

  LinearQuadraticTerms terms_;
  std::shared_ptr<CostSum> extra_;
};

}  // namespace quadmpc::solver
