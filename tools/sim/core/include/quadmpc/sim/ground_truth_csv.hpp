#pragma once
// DIR/ground_truth.csv: one row per ground-truth sample. The first 14 columns are fixed
// (header exactly t,x,y,z,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz: time in s, base position in the world
// frame, quaternion base -> world, linear velocity in the world frame, angular velocity in the
// base frame), then three columns per foot: <foot>_fx,<foot>_fy,<foot>_fz, the ground's force
// on the foot in the world frame (N), then one column per motor: q_<joint>, the joint's true
// angle (rad), which is what a video of the run poses the legs with.
#include <fstream>
#include <string>
#include <vector>

#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {

inline constexpr const char* kGroundTruthCsvHeader = "t,x,y,z,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz";

class GroundTruthCsv {
 public:
  // Throws std::runtime_error when the file cannot be written.
  // joints: the names of truth.joint_positions' entries, in order.
  GroundTruthCsv(const std::string& path, const std::vector<std::string>& feet,
                 const std::vector<std::string>& joints);
  void write(const GroundTruth& truth);
  void flush() { out_.flush(); }

 private:
  std::ofstream out_;
  char line_[1024];
};

}  // namespace quadmpc::sim
