#pragma once
// Continuous-time (differential) action model of a second-order system x = [q; v]:
// calc gives the acceleration a = f(x, u) (nv) and the cost rate l(x, u); calcDiff their
// derivatives on the state manifold. Integrated action models turn it into a discrete knot.
#include <memory>
#include <vector>

#include "quadmpc/solver/data_collector.hpp"
#include "quadmpc/solver/derivative_support.hpp"
#include "quadmpc/solver/scratch.hpp"
#include "quadmpc/solver/state.hpp"

namespace quadmpc::solver {

class DifferentialActionModelAbstract;
struct ConstraintData;

// Work space as in ActionDataAbstract: owned until an integrator's data lends its own (the
// integrator sets scratch before every call, since a ShootingProblem may lend it another).
struct DifferentialActionDataAbstract : DataCollectorAbstract, ScratchBinding {
  explicit DifferentialActionDataAbstract(const DifferentialActionModelAbstract& model);

  double cost = 0.0;
  Eigen::VectorXd xout;  // nv: acceleration
  // Row-major: the rigid-body algorithms produce the acceleration derivatives by rows, and the
  // backward pass reads them by rows (TransitionFactors), so neither side transposes them.
  RowMatrixXd Fx;       // nv × ndx
  RowMatrixXd Fu;       // nv × nu
  Eigen::VectorXd Lx;   // ndx
  Eigen::VectorXd Lu;   // nu
  Eigen::MatrixXd Lxx;  // ndx × ndx
  Eigen::MatrixXd Luu;  // nu × nu
  Eigen::MatrixXd Lxu;  // ndx × nu
  // Where Lx … Lxu may be nonzero after calcDiff (zero elsewhere): everywhere unless the model
  // knows better (a cost sum's union of term supports).
  DerivativeSupport cost_support;
  // As ActionDataAbstract::constraints.
  std::vector<ConstraintData*> constraints;
};

class DifferentialActionModelAbstract {
 public:
  DifferentialActionModelAbstract(std::shared_ptr<const StateAbstract> state, int nu);
  virtual ~DifferentialActionModelAbstract() = default;

  virtual void calc(DifferentialActionDataAbstract& data, ConstVectorRef x,
                    ConstVectorRef u) const = 0;
  // Terminal form: cost of x only (acceleration is not needed). Default: u = 0.
  virtual void calc(DifferentialActionDataAbstract& data, ConstVectorRef x) const;
  virtual void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                        ConstVectorRef u) const = 0;
  virtual void calcDiff(DifferentialActionDataAbstract& data, ConstVectorRef x) const;
  virtual void calcAndDiff(DifferentialActionDataAbstract& data, ConstVectorRef x,
                           ConstVectorRef u) const;

  virtual std::shared_ptr<DifferentialActionDataAbstract> createData() const;
  // As ActionModelAbstract::reserveScratch.
  virtual void reserveScratch(Scratch& scratch) const;

  const StateAbstract& state() const { return *state_; }
  const std::shared_ptr<const StateAbstract>& statePtr() const { return state_; }
  int nu() const { return nu_; }

 protected:
  const Eigen::VectorXd& zeroControl() const { return u_zero_; }

 private:
  std::shared_ptr<const StateAbstract> state_;
  int nu_;
  Eigen::VectorXd u_zero_;
};

}  // namespace quadmpc::solver
