#pragma once
// Blind-locomotion terrain for the simulator: static boxes on the ground plane, from a one-line
// description that the config (simulator.terrain) and quadmpc-lockstep --terrain share:
//
//   flat                                          the plane alone (the default)
//   step:height=H[,at=X]                          a step up of H m at x = X (H < 0: down; the
//                                                 robot then starts on a platform |H| high)
//   slope:angle=DEG[,at=X][,length=L]             a ramp rising DEG degrees from x = X for L m,
//                                                 then a plateau (DEG < 0: down from a plateau)
//   stairs:rise=R,run=D[,count=N][,at=X]          N steps of R m every D m (R < 0: down)
//   rough:amplitude=A[,cell=C][,seed=S][,at=X][,length=L]
//                                                 C-sized cells whose tops are uniform in
//                                                 [0, 2A] (A either side of their mean), from X
//
// Every terrain spans |y| ≤ kTerrainHalfWidth and x from X (default 1 m ahead of the start).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadmpc::sim {

inline constexpr double kTerrainHalfWidth = 3.0;  // m

struct TerrainBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // m, world
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // m
  double pitch = 0.0;  // rad about the world y axis (positive: the +x end lower)
};

struct Terrain {
  std::string description = "flat";
  std::vector<TerrainBox> boxes;
  double start_height = 0.0;  // m: the surface under the robot's start (x = y = 0)
};

// Parses the description. Throws std::invalid_argument naming the bad part.
Terrain makeTerrain(const std::string& description);

// The surface height at (x, y): the highest box top there, or 0 (the plane).
double terrainHeight(const Terrain& terrain, double x, double y);

}  // namespace quadmpc::sim
