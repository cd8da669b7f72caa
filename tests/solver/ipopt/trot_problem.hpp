#pragma once
// The q12 robot's trot for the cross-check: a short horizon (24 knots of 10 ms) through both
// diagonal stances, friction coefficient 0.3, built by LocomotionProblem from standing.
#include <memory>
#include <vector>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"

namespace quadmpc::solver::test {

struct TrotProblem {
  std::unique_ptr<LocomotionProblem> loco;
  std::vector<Eigen::VectorXd> xs, us;  // the standing guess
};

inline TrotProblem q12Trot() {
  // Bits: 0 LF, 1 RF, 2 LH, 3 RH; a trot pairs diagonal feet.
  constexpr StanceMask kAll = 0b1111, kLfRh = 0b1001, kRfLh = 0b0110;
  std::vector<StanceMask> schedule;
  for (auto [mask, n] : {std::pair{kAll, 2}, {kLfRh, 9}, {kAll, 2}, {kRfLh, 9}, {kAll, 2}}) {
    schedule.insert(schedule.end(), static_cast<std::size_t>(n), mask);
  }
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  LocomotionSettings settings;
  settings.feet = {kQ12Feet[0], kQ12Feet[1], kQ12Feet[2], kQ12Feet[3]};
  settings.knots = static_cast<int>(schedule.size());
  settings.dt = 0.01;
  settings.mu = 0.3;
  TrotProblem p;
  p.loco = std::make_unique<LocomotionProblem>(model, x0, settings);
  LocomotionCommand cmd;
  cmd.vx = 0.2;
  cmd.step_height = 0.05;
  p.loco->update(x0, schedule, cmd);
  p.loco->standingGuess(x0, p.xs, p.us);
  return p;
}

}  // namespace quadmpc::solver::test
