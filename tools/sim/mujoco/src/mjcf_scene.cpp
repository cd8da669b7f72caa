#include "quadmpc/sim/mujoco/mjcf_scene.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <sstream>

namespace quadmpc::sim {
namespace {

// Shortest text that reads back as the same double.
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string numbers(std::initializer_list<double> values) {
  std::string text;
  for (const double value : values) {
    if (!text.empty()) text.push_back(' ');
    text.append(number(value));
  }
  return text;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string position_and_orientation(const UrdfPose& pose) {
  const Eigen::Quaterniond q(rpy_rotation(pose.rpy));
  return "pos=\"" + numbers({pose.xyz.x(), pose.xyz.y(), pose.xyz.z()}) + "\" quat=\"" +
         numbers({q.w(), q.x(), q.y(), q.z()}) + "\"";
}

void write_inertial(std::ostream& out, const UrdfInertial& inertial, const std::string& indent) {
  // Principal axes computed here (see principal_inertia) rather than MJCF's fullinertia, whose
  // decomposition in MuJoCo is less accurate.
  const PrincipalInertia principal = principal_inertia(inertial);
  const Eigen::Vector3d& c = inertial.origin.xyz;
  const Eigen::Quaterniond& q = principal.axes;
  const Eigen::Vector3d& d = principal.moments;
  out << indent << "<inertial pos=\"" << numbers({c.x(), c.y(), c.z()}) << "\" quat=\""
      << numbers({q.w(), q.x(), q.y(), q.z()}) << "\" mass=\"" << number(inertial.mass)
      << "\" diaginertia=\"" << numbers({d.x(), d.y(), d.z()}) << "\"/>\n";
}

void write_geom(std::ostream& out, const SceneGeom& geom, const std::string& indent) {
  const Eigen::Vector3d& p = geom.position;
  const Eigen::Quaterniond& q = geom.orientation;
  out << indent << "<geom ";
  if (!geom.name.empty()) out << "name=\"" << escaped(geom.name) << "\" ";
  out << "pos=\"" << numbers({p.x(), p.y(), p.z()}) << "\" quat=\""
      << numbers({q.w(), q.x(), q.y(), q.z()}) << "\" type=\"" << geom.type << "\"";
  if (geom.type == "mesh") {
    out << " mesh=\"" << escaped(geom.mesh) << "\"";
  } else {
    out << " size=\"";
    for (std::size_t i = 0; i < geom.size.size(); ++i)
      out << (i ? " " : "") << number(geom.size[i]);
    out << "\"";
  }
  if (geom.ground_only) {
    out << " contype=\"" << kGroundOnlyContype << "\" conaffinity=\"" << kGroundOnlyConaffinity
        << "\"";
  }
  out << "/>\n";
}

void write_assets(std::ostream& out, const CollisionPlan& collisions) {
  if (collisions.meshes.empty()) return;
  out << "  <asset>\n";
  for (const MeshAsset& mesh : collisions.meshes) {
    const Eigen::Vector3d& s = mesh.scale;
    out << "    <mesh name=\"" << escaped(mesh.name) << "\" file=\"" << escaped(mesh.file)
        << "\" scale=\"" << numbers({s.x(), s.y(), s.z()}) << "\"/>\n";
  }
  out << "  </asset>\n";
}

void write_joint(std::ostream& out, const UrdfJoint& joint, const SceneOptions& options,
                 const std::string& indent) {
  if (joint.type == "fixed") return;  // a body without a joint is welded to its parent
  out << indent << "<joint name=\"" << escaped(joint.name) << "\" type=\""
      << (joint.type == "prismatic" ? "slide" : "hinge") << "\" axis=\""
      << numbers({joint.axis.x(), joint.axis.y(), joint.axis.z()}) << "\" armature=\""
      << number(options.armature) << "\"";
  if (joint.position_limits) {
    out << " limited=\"true\" range=\""
        << numbers({joint.position_limits->first, joint.position_limits->second}) << "\"";
  } else {
    out << " limited=\"false\"";
  }
  out << "/>\n";
}

void write_body(std::ostream& out, const UrdfDescription& robot, const CollisionPlan& collisions,
                const std::string& link_name, const UrdfJoint* joint, BaseJoint base,
                const SceneOptions& options, int depth) {
  const std::string indent(2 * depth, ' ');
  const std::string inner(2 * depth + 2, ' ');
  const UrdfLink& link = robot.link(link_name);
  out << indent << "<body name=\"" << escaped(link.name) << "\" "
      << position_and_orientation(joint != nullptr ? joint->origin : UrdfPose{}) << ">\n";
  if (joint != nullptr) {
    write_joint(out, *joint, options, inner);
  } else if (base == BaseJoint::kFloating) {
    out << inner << "<freejoint name=\"" << kFloatingBaseJointName << "\"/>\n";
  }
  if (link.inertial && link.inertial->mass > 0.0) write_inertial(out, *link.inertial, inner);
  if (const auto geoms = collisions.geoms.find(link.name); geoms != collisions.geoms.end()) {
    for (const SceneGeom& geom : geoms->second) write_geom(out, geom, inner);
  }
  for (const UrdfJoint* child : robot.child_joints(link.name)) {
    write_body(out, robot, collisions, child->child, child, base, options, depth + 1);
  }
  out << indent << "</body>\n";
}

}  // namespace

std::string make_mjcf_scene(const UrdfDescription& robot, BaseJoint base,
                            const SceneOptions& options, const CollisionPlan& collisions) {
  std::ostringstream out;
  out << "<mujoco model=\"" << escaped(robot.tree.robot_name)
      << "\">\n"
      // The same compiler settings as the URDF import, so both give the same model.
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"true\"/>\n"
      << "  <option timestep=\"" << number(options.timestep) << "\" gravity=\"0 0 -9.81\"/>\n";
  write_assets(out, collisions);
  out << "  <worldbody>\n";
  if (options.ground) {
    out << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" friction=\""
        << numbers({options.ground_friction, 0.005, 0.0001}) << "\" contype=\"" << kGroundContype
        << "\" conaffinity=\"" << kGroundConaffinity << "\"/>\n";
  }
  for (std::size_t i = 0; i < options.terrain.size(); ++i) {
    const TerrainBox& b = options.terrain[i];
    out << "    <geom name=\"terrain" << i << "\" type=\"box\" pos=\""
        << numbers({b.centre.x(), b.centre.y(), b.centre.z()}) << "\" size=\""
        << numbers({b.half_size.x(), b.half_size.y(), b.half_size.z()}) << "\" euler=\""
        << numbers({0.0, b.pitch, 0.0}) << "\" friction=\""
        << numbers({options.ground_friction, 0.005, 0.0001}) << "\" contype=\"" << kGroundContype
        << "\" conaffinity=\"" << kGroundConaffinity << "\" rgba=\"0.55 0.5 0.45 1\"/>\n";
  }
  write_body(out, robot, collisions, robot.tree.root_link, nullptr, base, options, 2);
  out << "  </worldbody>\n";
  if (options.torque_motors && !robot.tree.moving_joints.empty()) {
    out << "  <actuator>\n";
    for (const std::string& joint : robot.tree.moving_joints) {
      out << "    <motor name=\"" << escaped(joint) << "\" joint=\"" << escaped(joint)
          << "\" gear=\"1\"";
      if (options.torque_limit > 0.0) {
        out << " ctrllimited=\"true\" ctrlrange=\""
            << numbers({-options.torque_limit, options.torque_limit}) << "\"";
      }
      out << "/>\n";
    }
    out << "  </actuator>\n";
  }
  out << "</mujoco>\n";
  return out.str();
}

MujocoRobot load_mujoco_scene(const std::string& urdf_path, BaseJoint base,
                              const SceneOptions& options) {
  const UrdfDescription robot = read_urdf_description(read_text_file(urdf_path), urdf_path);
  if (base == BaseJoint::kFloating && robot.tree.root_link == "world") {
    throw UrdfError(urdf_path + ": the root link is 'world'; it cannot have a floating base");
  }
  CollisionOptions collision_options;
  collision_options.feet = options.feet;
  collision_options.foot_radius = options.foot_radius;
  collision_options.mesh_search_path = options.mesh_search_path;
  collision_options.floating_base = base == BaseJoint::kFloating && options.ground;
  const CollisionPlan collisions = plan_collision_geometry(robot, urdf_path, collision_options);
  emit_warnings(collisions.warnings, options.warn);
  if (!collisions.refusal.empty()) throw UrdfError(collisions.refusal);
  std::vector<VirtualFile> files;
  for (const MeshAsset& mesh : collisions.meshes) files.push_back({mesh.file, mesh.data});
  MjModelPtr model =
      compile_mujoco_text(make_mjcf_scene(robot, base, options, collisions), urdf_path, files);
  use_exact_inertias(*model, robot, urdf_path);
  return make_mujoco_robot(std::move(model), robot.tree, base, urdf_path);
}

}  // namespace quadmpc::sim
