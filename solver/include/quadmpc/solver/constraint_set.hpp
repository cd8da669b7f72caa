#pragma once
// The set C a constraint residual must lie in, r(x, u) ∈ C, row by row: equality (r = 0), the
// negative orthant (r ≤ 0) or a box (lower ≤ r ≤ upper). All three are separable, so the
// augmented Lagrangian needs only the projection Π_C of one row at a time; the box bounds change in
// place between solves, like a cost's reference.
#include "quadmpc/solver/types.hpp"

namespace quadmpc::solver {

class ConstraintSet {
 public:
  enum class Kind { kEquality, kNegativeOrthant, kBox };

  static ConstraintSet equality(int nr);
  static ConstraintSet negativeOrthant(int nr);
  // Throws std::invalid_argument unless lower ≤ upper row by row (infinite bounds allowed).
  static ConstraintSet box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  Kind kind() const { return kind_; }
  int nr() const { return nr_; }

  // Π_C of row i's value s.
  double project(int i, double s) const {
    switch (kind_) {
      case Kind::kEquality:
        return 0.0;
      case Kind::kNegativeOrthant:
        return s < 0.0 ? s : 0.0;
      case Kind::kBox:
        break;
    }
    return s < lower_[i] ? lower_[i] : (s > upper_[i] ? upper_[i] : s);
  }

  // Box only; in place, allocation-free (sizes must match). Throws otherwise.
  void setBounds(ConstVectorRef lower, ConstVectorRef upper);
  void setRowBounds(int i, double lower, double upper);
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

 private:
  ConstraintSet(Kind kind, int nr) : kind_(kind), nr_(nr) {}
  Kind kind_;
  int nr_;
  Eigen::VectorXd lower_, upper_;  // box only
};

}  // namespace quadmpc::solver
