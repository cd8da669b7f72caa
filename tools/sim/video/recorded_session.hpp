#pragma once
// A finished tools/demo session as its recordings left it in DIR, read for the video:
//   ground_truth.csv  quadmpc-sim --out: the base pose, the feet's forces and the joint angles at
//                     500 Hz, simulated seconds (required)
//   sim_clock.csv     quadmpc-sim --out: the CLOCK_MONOTONIC time of simulated time, one row at
//                     the start and one after each pause of the world
//   phases.csv        tools/demo: when each phase began (CLOCK_MONOTONIC) and its command
//   solves.csv        quadmpcd --record: one row per MPC solve (CLOCK_MONOTONIC), with the
//                     velocity it was asked for
// The last three only add the caption's phase, command and solver rate; without sim_clock.csv
// the two clocks cannot be matched and the caption has the time and the speed alone.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/sim/caption.hpp"
#include "quadmpc/sim/mujoco/mujoco_model.hpp"
#include "quadmpc/sim/robot_scene.hpp"

namespace quadmpc::sim {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RecordedSession {
 public:
  // robot: the scene the ground truth is posed in (sim_scene.hpp); feet: its foot links, in the
  // CSV's order. Throws RecordingError naming the file and what is wrong with it.
  RecordedSession(const std::string& directory, const MujocoRobot& robot,
                  const std::vector<std::string>& feet);

  // The simulated time span worth watching: from 1 s before the first phase (the robot lying
  // still before that) to the last ground-truth row.
  double start() const { return start_; }
  double end() const { return end_; }
  // The middle of the walk phase, for the poster frame (the middle of the span without one).
  double poster_time() const;

  SceneState state_at(double t) const;
  CaptionFields caption_at(double t) const;

 private:
  struct Phase {
    double monotonic_s;
    std::string name;
  };
  struct Solve {
    double monotonic_s;
    Eigen::Vector3d command;
  };
  std::size_t row_at(double t) const;
  // Simulated time to CLOCK_MONOTONIC (from_sim) or back, through sim_clock.csv.
  std::optional<double> other_clock(double x, bool from_sim) const;

  std::vector<std::vector<double>> truth_;                        // rows of ground_truth.csv
  int time_ = 0, position_ = 0, orientation_ = 0, velocity_ = 0;  // its columns t, x, qx, vx
  int nq_ = 0;
  std::vector<double> qpos0_;
  int base_qpos_ = 0;
  std::vector<std::pair<int, int>> joint_columns_;  // (CSV column, qpos index)
  std::vector<int> force_columns_;                  // first of fx, fy, fz per foot
  std::vector<std::pair<double, double>> clock_;    // (simulated t, CLOCK_MONOTONIC s)
  std::vector<Phase> phases_;
  std::vector<Solve> solves_;
  double start_ = 0.0;
  double end_ = 0.0;
};

}  // namespace quadmpc::sim
