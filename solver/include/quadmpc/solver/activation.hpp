#pragma once
// Activations a(r) that turn a residual r ∈ R^nr into a scalar cost. All activations here are
// separable, so the Hessian is stored as its diagonal (Arr), which keeps the Gauss-Newton cost
// Hessian Rᵀ·diag(Arr)·R cheap.
#include <memory>

#include "quadmpc/solver/types.hpp"

namespace quadmpc::solver {

struct ActivationData {
  virtual ~ActivationData() = default;
  explicit ActivationData(int nr) : Ar(Eigen::VectorXd::Zero(nr)), Arr(Eigen::VectorXd::Zero(nr)) {}
  double a = 0.0;
  Eigen::VectorXd Ar;   // ∂a/∂r
  Eigen::VectorXd Arr;  // diagonal of ∂²a/∂r²
};

class ActivationModelAbstract {
 public:
  explicit ActivationModelAbstract(int nr);
  virtual ~ActivationModelAbstract() = default;
  virtual void calc(ActivationData& data, ConstVectorRef r) const = 0;
  virtual void calcDiff(ActivationData& data, ConstVectorRef r) const = 0;
  // Activations that keep per-knot state (the augmented Lagrangian's multipliers) extend it.
  virtual std::unique_ptr<ActivationData> createData() const {
    return std::make_unique<ActivationData>(nr_);
  }
  int nr() const { return nr_; }

 private:
  int nr_;
};

// a = ½‖r‖²
class ActivationQuad final : public ActivationModelAbstract {
 public:
  explicit ActivationQuad(int nr) : ActivationModelAbstract(nr) {}
  void calc(ActivationData& data, ConstVectorRef r) const override;
  void calcDiff(ActivationData& data, ConstVectorRef r) const override;
};

// a = ½ Σ wᵢ rᵢ²; the weights can be changed in place between solves.
class ActivationWeightedQuad final : public ActivationModelAbstract {
 public:
  explicit ActivationWeightedQuad(const Eigen::VectorXd& weights);
  void calc(ActivationData& data, ConstVectorRef r) const override;
  void calcDiff(ActivationData& data, ConstVectorRef r) const override;
  void setWeights(ConstVectorRef weights);
  const Eigen::VectorXd& weights() const { return weights_; }

 private:
  Eigen::VectorXd weights_;
};

// a = Σ wᵢ (√(ε + rᵢ²) − √ε): a smooth absolute value, zero at r = 0.
class ActivationSmoothAbs final : public ActivationModelAbstract {
 public:
  ActivationSmoothAbs(const Eigen::VectorXd& weights, double eps = 1e-3);
  void calc(ActivationData& data, ConstVectorRef r) const override;
  void calcDiff(ActivationData& data, ConstVectorRef r) const override;
  void setWeights(ConstVectorRef weights);

 private:
  Eigen::VectorXd weights_;
  double eps_;
};

// a = ½ Σ wᵢ (max(rᵢ − ubᵢ, 0)² + min(rᵢ − lbᵢ, 0)²): zero inside [lb, ub], quadratic outside.
class ActivationQuadraticBarrier final : public ActivationModelAbstract {
 public:
  ActivationQuadraticBarrier(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub);
  ActivationQuadraticBarrier(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub,
                             const Eigen::VectorXd& weights);
  void calc(ActivationData& data, ConstVectorRef r) const override;
  void calcDiff(ActivationData& data, ConstVectorRef r) const override;
  void setBounds(ConstVectorRef lb, ConstVectorRef ub);

 private:
  Eigen::VectorXd lb_;
  Eigen::VectorXd ub_;
  Eigen::VectorXd weights_;
};

}  // namespace quadmpc::solver
