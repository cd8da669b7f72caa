#pragma once
// The generic differential action model: any second-order dynamics plus a CostSum. The terminal
// form evaluates the costs only (with u = 0); it does not need the acceleration.
#include <memory>

#include "quadmpc/solver/cost_sum.hpp"
#include "quadmpc/solver/differential_action.hpp"
#include "quadmpc/solver/differential_dynamics.hpp"

namespace quadmpc::solver {

class DifferentialActionModelCosted;

struct DifferentialActionDataCosted : DifferentialActionDataAbstract {
  explicit DifferentialActionDataCosted(const DifferentialActionModelCosted& model);
  std::unique_ptr<DifferentialDynamicsData> dynamics;
  std::unique_ptr<CostSumData> costs;
};

class DifferentialActionModelCosted final : public DifferentialActionModelAbstract {
 public:
  DifferentialActionModelCosted(std::shared_ptr<const DifferentialDynamicsAbstract> dynamics,
                                std::shared_ptr<CostSum> costs);

  void calc(DifferentialActionDataAbstract& data, ConstVectorRef x,
            ConstVectorRef u) const override;
  void calc(DifferentialActionDataAbstract& data, ConstVectorRef x) const override;
  void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                ConstVectorRef u) const override;
  void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x) const override;
  std::shared_ptr<DifferentialActionDataAbstract> createData() const override;

  const DifferentialDynamicsAbstract& dynamics() const { return *dynamics_; }
  // Mutable so references and weights can be changed between solves.
  CostSum& costs() const { return *costs_; }

 private:
  std::shared_ptr<const DifferentialDynamicsAbstract> dynamics_;
  std::shared_ptr<CostSum> costs_;
};

}  // namespace quadmpc::solver
