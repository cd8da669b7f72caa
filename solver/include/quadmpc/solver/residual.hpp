#pragma once
// Residuals r(x, u) ∈ R^nr with Jacobians on the state manifold. Residual data keeps a pointer to
// the knot's shared data (DataCollectorAbstract) so residuals of a multibody model can read the
// kinematics computed by the dynamics instead of recomputing them.
#include <memory>

#include "quadmpc/solver/data_collector.hpp"
#include "quadmpc/solver/derivative_support.hpp"
#include "quadmpc/solver/state.hpp"

namespace quadmpc::solver {

class ResidualModelAbstract;
struct CostData;
struct ActivationData;

struct ResidualData {
  ResidualData(const ResidualModelAbstract& model, DataCollectorAbstract* shared);
  virtual ~ResidualData() = default;
  Eigen::VectorXd r;   // nr
  Eigen::MatrixXd Rx;  // nr × ndx
  Eigen::MatrixXd Ru;  // nr × nu
  DataCollectorAbstract* shared;
};

class ResidualModelAbstract {
 public:
  ResidualModelAbstract(std::shared_ptr<const StateAbstract> state, int nr, int nu);
  virtual ~ResidualModelAbstract() = default;
  virtual void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const = 0;
  virtual void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const = 0;
  virtual std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const;
  // Gauss-Newton cost derivatives into cost: Lx = Rxᵀ·Ar, Lu = Ruᵀ·Ar, Lxx = Rxᵀ·diag(Arr)·Rx,
  // Luu, Lxu. The default uses dense products; residuals whose Jacobians are mostly identity or
  // zero override it to skip them.
  virtual void gaussNewton(const ResidualData& data, const ActivationData& activation,
                           CostData& cost) const;
  // The nonzero pattern gaussNewton produces (structural: fixed for the model's lifetime).
  virtual DerivativeSupport derivativeSupport() const;

  const StateAbstract& state() const { return *state_; }
  int nr() const { return nr_; }
  int nu() const { return nu_; }

 private:
  std::shared_ptr<const StateAbstract> state_;
  int nr_;
  int nu_;
};

// r = x ⊖ xref (manifold difference, via the state).
class ResidualState final : public ResidualModelAbstract {
 public:
  ResidualState(std::shared_ptr<const StateAbstract> state, const Eigen::VectorXd& xref, int nu);
  // Rx's constant part (outside the state's dense block) is set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  // Rx is [dense nb × nb, I] for states that say so (jacobianDenseBlock), Ru = 0.
  void gaussNewton(const ResidualData& data, const ActivationData& activation,
                   CostData& cost) const override;
  DerivativeSupport derivativeSupport() const override;
  // In place, no allocation.
  void setReference(ConstVectorRef xref);
  const Eigen::VectorXd& reference() const { return xref_; }

 private:
  Eigen::VectorXd xref_;
};

// r = u − uref.
class ResidualControl final : public ResidualModelAbstract {
 public:
  ResidualControl(std::shared_ptr<const StateAbstract> state, const Eigen::VectorXd& uref);
  // Ru = I is set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  // Rx = 0, Ru = I.
  void gaussNewton(const ResidualData& data, const ActivationData& activation,
                   CostData& cost) const override;
  DerivativeSupport derivativeSupport() const override;
  void setReference(ConstVectorRef uref);
  const Eigen::VectorXd& reference() const { return uref_; }

 private:
  Eigen::VectorXd uref_;
};

}  // namespace quadmpc::solver
