#pragma once
// Variants of the branch-sparse M⁻¹ solves that the derivatives use (internal to dynamics/).
#include "quadmpc/dynamics/data.hpp"

namespace quadmpc::dynamics::detail {

// x ← -M⁻¹·rhs (rhs and x the same shape, row-major, not overlapping), with data.Mfactor: the
// negation and the copy of the right-hand side ride on the first sweep.
void solveMassMatrixRowsNegated(const Model& model, const Data& data,
                                const Eigen::Ref<const RowMatrixX>& rhs, Eigen::Ref<RowMatrixX> x);

}  // namespace quadmpc::dynamics::detail
