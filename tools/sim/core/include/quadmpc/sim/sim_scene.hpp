#pragma once
// The simulator's MuJoCo scene of a config: the robot's URDF with the ground, the terrain, the
// torque motors, the armature and the feet's collision spheres. The simulation steps it; the
// video renderer (tools/sim/video) poses it from a recorded ground truth, so both show the same
// robot on the same ground.
#include "quadmpc/sim/mujoco/collision_geometry.hpp"
#include "quadmpc/sim/mujoco/mujoco_model.hpp"
#include "quadmpc/sim/mujoco/terrain.hpp"
#include "quadmpc/sim/sim_config.hpp"

namespace quadmpc::sim {

// The config's simulator.terrain. Throws SimConfigError naming the key.
Terrain sim_terrain(const SimConfig& config);

// Compiles the scene (warnings about the collision geometry to `warn`). Throws SimConfigError,
// UrdfError.
MujocoRobot load_sim_scene(const SimConfig& config, const Terrain& terrain,
                           const WarningSink& warn = {});

}  // namespace quadmpc::sim
