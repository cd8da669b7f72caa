#include "quadmpc/solver/constraint_set.hpp"

#include <stdexcept>
#include <string>

namespace quadmpc::solver {

namespace {

void checkBounds(ConstVectorRef lower, ConstVectorRef upper) {
  if (lower.size() != upper.size()) {
    throw std::invalid_argument("ConstraintSet::box: lower and upper sizes differ");
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    // Written so that a NaN bound fails too.
    if (!(lower[i] <= upper[i])) {
      throw std::invalid_argument("ConstraintSet::box: lower > upper (or NaN) at row " +
                                  std::to_string(i));
    }
  }
}

}  // namespace

ConstraintSet ConstraintSet::equality(int nr) {
  if (nr <= 0) throw std::invalid_argument("ConstraintSet: nr must be > 0");
  return ConstraintSet(Kind::kEquality, nr);
}

ConstraintSet ConstraintSet::negativeOrthant(int nr) {
  if (nr <= 0) throw std::invalid_argument("ConstraintSet: nr must be > 0");
  return ConstraintSet(Kind::kNegativeOrthant, nr);
}

ConstraintSet ConstraintSet::box(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() <= 0) throw std::invalid_argument("ConstraintSet: nr must be > 0");
  checkBounds(lower, upper);
  ConstraintSet set(Kind::kBox, static_cast<int>(lower.size()));
  set.lower_ = lower;
  set.upper_ = upper;
  return set;
}

void ConstraintSet::setRowBounds(int i, double lower, double upper) {
  if (kind_ != Kind::kBox) throw std::logic_error("ConstraintSet::setRowBounds: not a box");
  if (i < 0 || i >= nr_) throw std::out_of_range("ConstraintSet::setRowBounds: row");
  if (!(lower <= upper)) throw std::invalid_argument("ConstraintSet::setRowBounds: lower > upper");
  lower_[i] = lower;
  upper_[i] = upper;
}

void ConstraintSet::setBounds(ConstVectorRef lower, ConstVectorRef upper) {
  if (kind_ != Kind::kBox) throw std::logic_error("ConstraintSet::setBounds: not a box");
  if (lower.size() != nr_) throw std::invalid_argument("ConstraintSet::setBounds: wrong size");
  checkBounds(lower, upper);
  lower_ = lower;
  upper_ = upper;
}

}  // namespace quadmpc::solver
