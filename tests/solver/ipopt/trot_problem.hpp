#pragma once
// The q12 robot's trot for the cross-check: a short horizon (24 knots of 10 ms) through both
// diagonal stances on a slippery floor, built by LocomotionProblem from standing, with its
// constraint terms: friction cones (coefficient 0.3) with a minimum normal force, joint position
// limits and the torque box.
#include <memory>
#include <utility>
#include <vector>

#include "multibody_test_support.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"

namespace quadmpc::solver::test {

struct TrotProblem {
  std::unique_ptr<LocomotionProblem> loco;
  std::vector<Eigen::VectorXd> xs, us;  // the standing guess
};

inline TrotProblem q12Trot() {
  std::vector<StanceMask> schedule;
  for (auto [mask, n] : {std::pair{kAll, 2}, {kLfRh, 9}, {kAll, 2}, {kRfLh, 9}, {kAll, 2}}) {
    schedule.insert(schedule.end(), static_cast<std::size_t>(n), mask);
  }
  auto model = q12Model();
  const Eigen::VectorXd x0 = q12StandingState(*model);
  LocomotionSettings settings = q12Settings(static_cast<int>(schedule.size()));
  settings.mu = 0.3;
  settings.min_normal_force = 1.0;
  settings.torque_limits = true;
  // The torque box as the constraint term only: the models' control bounds would have ProxDDP
  // (a Box-FDDP underneath) project onto them instead, which the transcription does not see.
  settings.torque_bounds = false;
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
