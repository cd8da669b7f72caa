#pragma once
// What the simulator's pictures show, shared by the offscreen renderer (scenario render events,
// the demo's video) and the live window (--view), so that both draw the same robot the same way:
// - the collision shapes (q12: the trunk box and the foot spheres) in orange on a light ground,
//   and each link as a blue capsule from its parent's frame, since the URDF is loaded without
//   visuals;
// - a checkered floor around the robot: on a plain ground a camera that follows the robot would
//   show no motion at all;
// - the ground's force on each foot as a red arrow (0.4 m per robot weight);
// - the commanded velocity as a green arrow from the trunk (the distance covered in 1 s);
// - the controller's plan when known: the trunk's path and the footholds.
//
// The scene keeps its own copy of the model and its own state, posed by kinematics alone from a
// qpos: the simulation's state is only read, never touched.
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace quadmpc::sim {

// One picture's worth of the world, whether from the running simulation or a recording.
struct SceneState {
  double t = 0.0;            // s of simulated time
  std::vector<double> qpos;  // the scene model's qpos (the floating base first)
  // The ground's force on each foot, world frame, N, in the order of the scene's feet; empty:
  // no arrows.
  std::vector<Eigen::Vector3d> foot_forces;
  // The commanded base velocity, when known: vx, vy (m/s, in the base's heading frame) and the
  // yaw rate (rad/s).
  std::optional<Eigen::Vector3d> command;
  // The controller's plan, world frame: the trunk's path (a thin blue line, drawn 8 cm above
  // the trunk's centre) and the footholds (cyan spheres). Empty: not drawn.
  std::vector<Eigen::Vector3d> plan_base, plan_footholds;
};

// A free camera looking at a point: the renderers aim it at the trunk to follow the robot.
struct CameraAim {
  double distance = 1.4;     // m from the point looked at
  double azimuth = 135.0;    // deg about world z
  double elevation = -20.0;  // deg, negative looks down
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();
};
mjvCamera free_camera(const CameraAim& aim);

class RobotScene {
 public:
  // model: the simulator's scene (restyled in a copy). feet: the links whose forces
  // SceneState::foot_forces holds, in that order. offscreen_width/height: the size of the
  // offscreen buffer a renderer may ask for (0: MuJoCo's default).
  RobotScene(const mjModel& model, const std::vector<std::string>& feet, int offscreen_width = 0,
             int offscreen_height = 0);
  ~RobotScene();
  RobotScene(const RobotScene&) = delete;
  RobotScene& operator=(const RobotScene&) = delete;

  const mjModel& model() const { return *model_; }
  int base_body() const { return base_body_; }
  // Where the trunk is in the posed state (what a following camera looks at).
  Eigen::Vector3d base_position() const;

  // Poses the scene's own state from state.qpos (which must have the model's nq entries).
  void pose(const SceneState& state);
  // Poses it as `data` is (a state of the same model).
  void pose(const mjData& data);

  // The geometry of the posed state seen by `camera`, with the arrows of `state` (nullptr: none).
  mjvScene& update(const mjvCamera& camera, const SceneState* state);

 private:
  void add_links();
  void add_floor_tiles();
  void add_foot_forces(const std::vector<Eigen::Vector3d>& forces);
  void add_command(const Eigen::Vector3d& command);
  void add_plan(const SceneState& state);
  mjvGeom* new_decor_geom(int type, const float rgba[4]);

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mjvScene scene_;
  mjvOption option_;
  int base_body_ = 0;
  std::vector<int> foot_bodies_;
  double weight_ = 1.0;  // N, the robot's
};

// Draws `scene` into the current buffer of `gl` (whose GL context is current), with a caption
// line at the top left and a second line at the bottom left (empty: none).
void draw_scene(mjvScene& scene, const mjrContext& gl, const mjrRect& viewport,
                const std::string& caption, const std::string& footer = {});

}  // namespace quadmpc::sim
