#pragma once
// The simulator's scene: the robot written as MJCF from its URDF (so a ground plane, motors,
// armature and the timestep can be added), with every number printed to full precision. It is
// the same robot as MuJoCo's own URDF import (mujoco_model.hpp); a test compares the two. Its
// collision geometry is decided by collision_geometry.hpp: primitives, loadable meshes, and
// shapes synthesized where meshes cannot be used.
#include <optional>
#include <string>
#include <vector>

#include "quadmpc/sim/mujoco/collision_geometry.hpp"
#include "quadmpc/sim/mujoco/mujoco_model.hpp"
#include "quadmpc/sim/mujoco/terrain.hpp"
#include "quadmpc/sim/mujoco/urdf_description.hpp"

namespace quadmpc::sim {

struct SceneOptions {
  double timestep = 0.001;       // s
  double armature = 0.0;         // reflected rotor inertia on every moving joint, kg·m² (or kg)
  bool ground = true;            // a plane at z = 0
  double ground_friction = 0.8;  // sliding friction coefficient of the ground
  std::vector<TerrainBox> terrain;  // static boxes on the ground, with its friction (terrain.hpp)
  bool torque_motors = true;        // one torque actuator per moving joint, named after the joint
  double torque_limit = 0.0;        // |command| bound of the motors, N·m; 0 leaves them unbounded
  std::vector<std::string> feet;    // foot links: a sphere where they have no shape
  std::optional<double> foot_radius;          // m, of those spheres
  std::vector<std::string> mesh_search_path;  // folders for package:// mesh URIs
  WarningSink warn;                           // dropped meshes and the like; empty: stderr
};

// The scene's MJCF with the collision geometry of `collisions` (its meshes are referred to by
// their virtual file names: compile with them).
std::string make_mjcf_scene(const UrdfDescription& robot, BaseJoint base,
                            const SceneOptions& options, const CollisionPlan& collisions);

// Reads the URDF, plans its collision geometry (warnings to options.warn) and compiles its
// scene. Actuator i drives tree.moving_joints[i]. Throws UrdfError when the plan refuses the
// robot (a foot with nothing to stand on).
MujocoRobot load_mujoco_scene(const std::string& urdf_path, BaseJoint base,
                              const SceneOptions& options);

}  // namespace quadmpc::sim
