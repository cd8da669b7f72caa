#pragma once
// A weighted sum of named cost terms. Terms are added at set-up; afterwards weights, the active
// flag and (through the term's residual/activation) references can be changed in place between
// solves without allocation. Index-based accessors are the real-time path; name look-ups compare
// strings without allocating but cost a linear scan.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "quadmpc/solver/activation_augmented_lagrangian.hpp"
#include "quadmpc/solver/cost.hpp"

namespace quadmpc::solver {

class CostSum;

// Storage for a cost sum's derivatives that belongs to someone else: a knot's own Lx … Lxu, so
// the sums are formed where the knot keeps them instead of being copied there after every
// calcDiff (a 36 × 36 copy a knot, from memory, with a hundred knots).
struct CostDerivativeTargets {
  Eigen::VectorXd* Lx;
  Eigen::VectorXd* Lu;
  Eigen::MatrixXd* Lxx;
  Eigen::MatrixXd* Luu;
  Eigen::MatrixXd* Lxu;
};

struct CostSumData {
 private:
  struct Storage {
    Eigen::VectorXd Lx, Lu;
    Eigen::MatrixXd Lxx, Luu, Lxu;
  };
  Storage own_;  // used when no targets are given (declared first: the references below bind it)

 public:
  CostSumData(const CostSum& model, DataCollectorAbstract* shared);
  // The sums live in targets (resized and zeroed here; nobody else may write them afterwards:
  // calcDiff only clears what it wrote before).
  CostSumData(const CostSum& model, DataCollectorAbstract* shared,
              const CostDerivativeTargets& targets);
  CostSumData(const CostSumData&) = delete;
  CostSumData& operator=(const CostSumData&) = delete;

  double cost = 0.0;
  Eigen::VectorXd& Lx;
  Eigen::VectorXd& Lu;
  Eigen::MatrixXd& Lxx;
  Eigen::MatrixXd& Luu;
  Eigen::MatrixXd& Lxu;
  std::vector<std::unique_ptr<CostData>> terms;
  // The activation data of the constraint terms, in term order (set-up; the solver's view of the
  // knot's multipliers). An inactive constraint's data reads as satisfied: zero ν̂, violation
  // and value.
  std::vector<ConstraintData*> constraints;
  // Where the sums may be nonzero: the union of the supports of the terms the last calcDiff
  // added (nothing before the first). The next calcDiff assigns its own union rather than adding
  // to zeros, and zeroes beforehand only if that would leave part of this unwritten.
  DerivativeSupport written;
};

class CostSum {
 public:
  struct Term {
    std::string name;
    std::shared_ptr<CostModelResidual> cost;
    double weight;
    bool active;
    bool constraint = false;  // an augmented-Lagrangian term (addConstraint), weight 1
  };

  CostSum(std::shared_ptr<const StateAbstract> state, int nu);

  // Set-up only (allocates). Throws on a duplicate name or mismatched dimensions.
  int addTerm(const std::string& name, std::shared_ptr<CostModelResidual> cost, double weight,
              bool active = true);

  // A constraint residual ∈ set, as the augmented-Lagrangian term of
  // activation_augmented_lagrangian.hpp (weight 1): ProxDDP updates its multipliers and μ; other
  // solvers see the penalty 1/(2·mu_default)·dist²(r, set). Set-up only; throws like addTerm.
  int addConstraint(const std::string& name, std::shared_ptr<ResidualModelAbstract> residual,
                    ConstraintSet set, double mu_default, bool active = true);
  int constraintCount() const;  // terms added by addConstraint
  // The augmented-Lagrangian activation of constraint term `index` (its set's bounds change in
  // place). Throws when the term is not a constraint.
  ActivationAugmentedLagrangian& constraintActivation(int index) const;

  int termIndex(std::string_view name) const;  // -1 when absent
  Term& term(int index) { return terms_.at(static_cast<std::size_t>(index)); }
  const Term& term(int index) const { return terms_.at(static_cast<std::size_t>(index)); }
  Term& term(std::string_view name);
  void setWeight(std::string_view name, double weight) { term(name).weight = weight; }
  void setActive(std::string_view name, bool active) { term(name).active = active; }
  int size() const { return static_cast<int>(terms_.size()); }

  void calc(CostSumData& data, ConstVectorRef x, ConstVectorRef u) const;
  void calcDiff(CostSumData& data, ConstVectorRef x, ConstVectorRef u) const;
  std::unique_ptr<CostSumData> createData(DataCollectorAbstract* shared) const;
  std::unique_ptr<CostSumData> createData(DataCollectorAbstract* shared,
                                          const CostDerivativeTargets& targets) const;

  const StateAbstract& state() const { return *state_; }
  int nu() const { return nu_; }

 private:
  std::shared_ptr<const StateAbstract> state_;
  int nu_;
  std::vector<Term> terms_;
};

}  // namespace quadmpc::solver
