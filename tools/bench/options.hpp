#pragma once
// Command line of quadmpc-bench.
#include <array>
#include <string>

namespace quadmpc::bench {

struct Options {
  std::string mode = "gait";    // "gait", "crocoddyl-walk" or "lq"
  std::string method = "fddp";  // fddp | box-fddp | proxddp
  // gait mode: the slippery-floor problem of the ProxDDP tests (friction 0.3, an 8-facet
  // pyramid, torque and joint velocity limits and swing clearance as constraints).
  bool constrained = false;
  // lq mode: the random constrained LQ (random_lq.hpp).
  int nx = 36, nu = 12, nc = 0, knots = 100;
  unsigned seed = 1;
  std::string urdf;
  std::array<std::string, 4> feet{"FL_foot", "FR_foot", "RL_foot", "RR_foot"};  // LF,RF,LH,RH
  std::string gait = "trot";                          // walk | trot (gait mode)
  std::array<double, 3> leg_posture{0.0, 0.9, -1.8};  // hip, thigh, calf of the standing pose
  int knots_per_step = 25;
  double dt = 0.01;
  int threads = 1;
  // The backward pass on the threads (SolverDDP::parallel_riccati): off | on | auto.
  std::string parallel_riccati = "off";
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
