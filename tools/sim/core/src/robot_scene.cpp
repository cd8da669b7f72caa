#include "quadmpc/sim/robot_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadmpc::sim {
namespace {

constexpr float kGroundRgba[4] = {0.8f, 0.8f, 0.78f, 1.0f};
constexpr float kTileRgba[4] = {0.66f, 0.66f, 0.64f, 1.0f};
constexpr float kRobotRgba[4] = {0.95f, 0.55f, 0.2f, 1.0f};
constexpr float kLinkRgba[4] = {0.35f, 0.45f, 0.6f, 1.0f};
constexpr float kForceRgba[4] = {0.85f, 0.1f, 0.1f, 1.0f};
constexpr float kCommandRgba[4] = {0.1f, 0.7f, 0.2f, 1.0f};
constexpr float kPlanRgba[4] = {0.2f, 0.4f, 1.0f, 0.9f};
constexpr float kFootholdRgba[4] = {0.1f, 0.85f, 0.9f, 0.9f};

constexpr double kTile = 0.5;            // m, the floor's checker
constexpr int kTilesAcross = 16;         // around the robot: 8 m x 8 m
constexpr double kArrowPerWeight = 0.4;  // m of force arrow per robot weight
constexpr double kCommandAheadS = 1.0;   // the command arrow: where it would go in 1 s
constexpr double kPlanLift = 0.08;       // m: the planned trunk path above the trunk's centre
constexpr int kMaxGeoms = 2000;

int free_joint_body(const mjModel& m) {
  for (int j = 0; j < m.njnt; ++j) {
    if (m.jnt_type[j] == mjJNT_FREE) return m.jnt_bodyid[j];
  }
  throw std::invalid_argument("the scene has no floating base");
}

}  // namespace

mjvCamera free_camera(const CameraAim& aim) {
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.distance = aim.distance;
  camera.azimuth = aim.azimuth;
  camera.elevation = aim.elevation;
  for (int k = 0; k < 3; ++k) camera.lookat[k] = aim.lookat[k];
  return camera;
}

RobotScene::RobotScene(const mjModel& model, const std::vector<std::string>& feet,
                       int offscreen_width, int offscreen_height)
    : model_(mj_copyModel(nullptr, &model)), base_body_(free_joint_body(model)) {
  data_ = mj_makeData(model_);
  mjModel& m = *model_;
  if (offscreen_width > 0) m.vis.global.offwidth = offscreen_width;
  if (offscreen_height > 0) m.vis.global.offheight = offscreen_height;
  // The collision shapes are all grey by default: a light ground, an orange robot and a brighter
  // headlight make the pictures readable.
  for (int g = 0; g < m.ngeom; ++g) {
    const float* rgba = m.geom_bodyid[g] == 0 ? kGroundRgba : kRobotRgba;
    std::copy(rgba, rgba + 4, m.geom_rgba + 4 * g);
  }
  for (int k = 0; k < 3; ++k) {
    m.vis.headlight.ambient[k] = 0.35f;
    m.vis.headlight.diffuse[k] = 0.7f;
  }
  for (const std::string& foot : feet) {
    const int body = mj_name2id(&m, mjOBJ_BODY, foot.c_str());
    if (body < 0) throw std::invalid_argument("the scene has no foot link '" + foot + "'");
    foot_bodies_.push_back(body);
  }
  weight_ = mj_getTotalmass(&m) * std::abs(m.opt.gravity[2]);
  if (!(weight_ > 0.0)) weight_ = 1.0;
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjv_makeScene(model_, &scene_, kMaxGeoms);
  mj_kinematics(model_, data_);
}

RobotScene::~RobotScene() {
  mjv_freeScene(&scene_);
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

Eigen::Vector3d RobotScene::base_position() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * base_body_);
}

void RobotScene::pose(const SceneState& state) {
  if (state.qpos.size() != static_cast<std::size_t>(model_->nq)) {
    throw std::invalid_argument("a scene state with " + std::to_string(state.qpos.size()) +
                                " qpos entries for a model with " + std::to_string(model_->nq));
  }
  std::copy(state.qpos.begin(), state.qpos.end(), data_->qpos);
  data_->time = state.t;
  mj_kinematics(model_, data_);
}

void RobotScene::pose(const mjData& data) {
  std::copy(data.qpos, data.qpos + model_->nq, data_->qpos);
  data_->time = data.time;
  mj_kinematics(model_, data_);
}

mjvScene& RobotScene::update(const mjvCamera& camera, const SceneState* state) {
  mjvCamera cam = camera;
  mjv_updateScene(model_, data_, &option_, nullptr, &cam, mjCAT_ALL, &scene_);
  add_links();
  add_floor_tiles();
  if (state != nullptr) {
    add_foot_forces(state->foot_forces);
    if (state->command) add_command(*state->command);
    add_plan(*state);
  }
  return scene_;
}

mjvGeom* RobotScene::new_decor_geom(int type, const float rgba[4]) {
  if (scene_.ngeom >= scene_.maxgeom) return nullptr;
  mjvGeom* geom = scene_.geoms + scene_.ngeom++;
  mjv_initGeom(geom, type, nullptr, nullptr, nullptr, rgba);
  geom->category = mjCAT_DECOR;
  return geom;
}

void RobotScene::add_links() {
  for (int b = 1; b < model_->nbody; ++b) {
    const int parent = model_->body_parentid[b];
    if (parent <= 0) continue;
    const mjtNum* a = data_->xpos + 3 * parent;
    const mjtNum* c = data_->xpos + 3 * b;
    mjvGeom* geom = new_decor_geom(mjGEOM_CAPSULE, kLinkRgba);
    if (geom == nullptr) return;
    mjv_makeConnector(geom, mjGEOM_CAPSULE, 0.012, a[0], a[1], a[2], c[0], c[1], c[2]);
  }
}

void RobotScene::add_floor_tiles() {
  // The dark squares of a checker on the plane, on a grid fixed to the world (so that they move
  // past a camera that follows the robot), just above the plane so they do not flicker into it.
  const Eigen::Vector3d centre = base_position();
  const long i0 = std::lround(centre.x() / kTile) - kTilesAcross / 2;
  const long j0 = std::lround(centre.y() / kTile) - kTilesAcross / 2;
  const mjtNum size[3] = {kTile / 2, kTile / 2, 0.0005};
  for (long i = i0; i < i0 + kTilesAcross; ++i) {
    for (long j = j0; j < j0 + kTilesAcross; ++j) {
      if ((i + j) % 2 != 0) continue;
      const mjtNum pos[3] = {(static_cast<double>(i) + 0.5) * kTile,
                             (static_cast<double>(j) + 0.5) * kTile, 0.0005};
      mjvGeom* geom = new_decor_geom(mjGEOM_BOX, kTileRgba);
      if (geom == nullptr) return;
      mjv_initGeom(geom, mjGEOM_BOX, size, pos, nullptr, kTileRgba);
      geom->category = mjCAT_DECOR;
    }
  }
}

void RobotScene::add_foot_forces(const std::vector<Eigen::Vector3d>& forces) {
  const std::size_t n = std::min(forces.size(), foot_bodies_.size());
  for (std::size_t f = 0; f < n; ++f) {
    const Eigen::Vector3d arrow = forces[f] * (kArrowPerWeight / weight_);
    if (arrow.norm() < 0.01) continue;  // a foot in the air
    const Eigen::Vector3d from(data_->xpos + 3 * foot_bodies_[f]);
    const Eigen::Vector3d to = from + arrow;
    mjvGeom* geom = new_decor_geom(mjGEOM_ARROW, kForceRgba);
    if (geom == nullptr) return;
    mjv_makeConnector(geom, mjGEOM_ARROW, 0.01, from.x(), from.y(), from.z(), to.x(), to.y(),
                      to.z());
  }
}

void RobotScene::add_command(const Eigen::Vector3d& command) {
  // vx, vy are in the base's heading frame: turned by the trunk's yaw only.
  const mjtNum* r = data_->xmat + 9 * base_body_;  // row-major rotation base -> world
  const double yaw = std::atan2(r[3], r[0]);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d velocity(c * command.x() - s * command.y(),
                                 s * command.x() + c * command.y(), 0.0);
  const Eigen::Vector3d arrow = velocity * kCommandAheadS;
  if (arrow.norm() < 0.01) return;  // standing still
  const Eigen::Vector3d from = base_position() + Eigen::Vector3d(0.0, 0.0, 0.12);
  const Eigen::Vector3d to = from + arrow;
  mjvGeom* geom = new_decor_geom(mjGEOM_ARROW, kCommandRgba);
  if (geom == nullptr) return;
  mjv_makeConnector(geom, mjGEOM_ARROW, 0.015, from.x(), from.y(), from.z(), to.x(), to.y(),
                    to.z());
}

void RobotScene::add_plan(const SceneState& state) {
  // The trunk's path is drawn a little above the trunk's centre, where its box does not hide it.
  const Eigen::Vector3d lift(0.0, 0.0, kPlanLift);
  for (std::size_t k = 1; k < state.plan_base.size(); ++k) {
    const Eigen::Vector3d a = state.plan_base[k - 1] + lift;
    const Eigen::Vector3d b = state.plan_base[k] + lift;
    if ((b - a).norm() < 1e-6) continue;  // a standing plan: knots on top of each other
    mjvGeom* geom = new_decor_geom(mjGEOM_CAPSULE, kPlanRgba);
    if (geom == nullptr) return;
    mjv_makeConnector(geom, mjGEOM_CAPSULE, 0.006, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  }
  for (const Eigen::Vector3d& f : state.plan_footholds) {
    mjvGeom* geom = new_decor_geom(mjGEOM_SPHERE, kFootholdRgba);
    if (geom == nullptr) return;
    const mjtNum size[3] = {0.015, 0.015, 0.015};
    const mjtNum pos[3] = {f.x(), f.y(), f.z()};
    mjv_initGeom(geom, mjGEOM_SPHERE, size, pos, nullptr, kFootholdRgba);
    geom->category = mjCAT_DECOR;
  }
}

void draw_scene(mjvScene& scene, const mjrContext& gl, const mjrRect& viewport,
                const std::string& caption, const std::string& footer) {
  mjr_render(viewport, &scene, &gl);
  if (!caption.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, caption.c_str(), nullptr, &gl);
  if (!footer.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, footer.c_str(), nullptr, &gl);
}

}  // namespace quadmpc::sim
