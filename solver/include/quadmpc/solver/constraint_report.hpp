#pragma once
// What a problem's constraint terms say about the knots' last evaluation, whichever solver ran.
#include "quadmpc/solver/shooting_problem.hpp"

namespace quadmpc::solver {

// The largest |r − Π_C(r)| over every knot's active constraint rows (infinite when one is NaN),
// as the knots' last calc left them.
double maxConstraintViolation(const ShootingProblem& problem);

}  // namespace quadmpc::solver
