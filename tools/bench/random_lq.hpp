#pragma once
// The constrained LQ of the literature's Riccati benchmarks, at a quadruped's size: random,
// well-conditioned stages x⁺ = A·x + B·u + c (A near the identity) with a diagonal positive cost
// and nc stagewise equality rows C·x + D·u + d = 0 (constraint terms, so ProxDDP's backward pass
// carries them), the initial state fixed by the shooting problem.
#include <memory>

#include "quadmpc/solver/shooting_problem.hpp"

namespace quadmpc::bench {

std::shared_ptr<solver::ShootingProblem> randomConstrainedLQ(int nx, int nu, int nc, int knots,
                                                             unsigned seed);

}  // namespace quadmpc::bench
