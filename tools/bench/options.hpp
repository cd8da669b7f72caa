#pragma once
// Command line of quadmpc-bench.
#include <array>
#include <string>

namespace quadmpc::bench {

struct Options {
  std::string mode = "gait";  // "gait" or "crocoddyl-walk"
  std::string urdf;
  std::array<std::string, 4> feet{"FL_foot", "FR_foot", "RL_foot", "RR_foot"};  // LF,RF,LH,RH
  std::string gait = "trot";                          // walk | trot (gait mode)
  std::array<double, 3> leg_posture{0.0, 0.9, -1.8};  // hip, thigh, calf of the standing pose
  int knots_per_step = 25;
  double dt = 0.01;
  int threads = 1;
  int iters = 1;                   // FDDP iterations per timed solve
  int repeats = 50;                // timed solves
  double vx = 0.2;                 // gait mode: commanded forward speed
  bool dense_transitions = false;  // backward pass without the factored Euler Jacobians (A/B)
  bool help = false;
};

// Throws std::invalid_argument with a message naming the bad option.
Options parseOptions(int argc, char** argv);
const char* usage();

}  // namespace quadmpc::bench
