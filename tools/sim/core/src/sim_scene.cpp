#include "quadmpc/sim/sim_scene.hpp"

#include <stdexcept>

#include "quadmpc/sim/mujoco/mjcf_scene.hpp"

namespace quadmpc::sim {

Terrain sim_terrain(const SimConfig& config) {
  try {
    return makeTerrain(config.simulator.terrain);
  } catch (const std::invalid_argument& e) {
    throw SimConfigError(config.path + ": simulator.terrain: " + e.what());
  }
}

MujocoRobot load_sim_scene(const SimConfig& config, const Terrain& terrain,
                           const WarningSink& warn) {
  SceneOptions scene;
  scene.timestep = config.simulator.timestep;
  scene.armature = config.robot.armature;
  scene.ground_friction = config.simulator.friction;
  scene.terrain = terrain.boxes;
  scene.torque_motors = true;
  scene.feet = config.robot.feet;
  scene.foot_radius = config.robot.foot_radius;
  scene.mesh_search_path = config.robot.mesh_search_path;
  scene.warn = warn;
  return load_mujoco_scene(config.robot.urdf_path, BaseJoint::kFloating, scene);
}

}  // namespace quadmpc::sim
