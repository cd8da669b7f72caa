// URDF (urdfdom) to Model: a depth-first walk that merges fixed joints into their moving parent.
#include "quadmpc/dynamics/urdf.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "inertia_check.hpp"

namespace quadmpc::dynamics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Beyond these a number is a typo (no robot is a kilometre long or a thousand tonnes heavy),
// and the algorithms' sums of products of such numbers overflow to infinity: a joint 1e308 m
// out, or a 1e308 kg link, gave a non-finite mass matrix (found with fuzz_urdf).
constexpr double kMaxLength = 1e3;   // m, of an <origin>
constexpr double kMaxMass = 1e6;     // kg
constexpr double kMaxInertia = 1e6;  // kg m², of an <inertia> entry
constexpr int kMaxDepth = 1000;      // links from the root to a leaf
// urdfdom recurses once per link of a chain too: 200 000 links overflowed the stack inside it
// (found with fuzz_urdf). Counted in the text, before it parses.
constexpr std::size_t kMaxLinks = 10000;
// Below this a link's mass is a placeholder (KDL-era descriptions give frame-only links 1e-6 kg
// so that tools which refused massless links would load them).
constexpr double kPlaceholderMass = 1e-4;

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string quotedList(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "'" : ", '") + n + "'";
  return text;
}

SE3 toSE3(const urdf::Pose& pose) {
  SE3 M;
  const Eigen::Quaterniond quat(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  M.R = quat.normalized().toRotationMatrix();
  M.p = Vector3(pose.position.x, pose.position.y, pose.position.z);
  return M;
}

class TreeBuilder {
 public:
  TreeBuilder(const std::string& source, Model& model) : source_(source), model_(model) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw ModelError("URDF " + source_ + ": " + what);
  }

  void checkOrigin(const urdf::Pose& origin, const std::string& element) const {
    for (const double x : {origin.position.x, origin.position.y, origin.position.z}) {
      if (!(std::abs(x) <= kMaxLength)) {
        fail(element + ": <origin> xyz " + number(x) + " m is beyond +-" + number(kMaxLength) +
             " m");
      }
    }
  }

  // The link's own inertia in its frame; zero mass when it has no <inertial> or a zero mass
  // (sensor and camera frames, "shoulder" frames). Only what no merge can make right fails
  // here; whether the inertia is physical is judged on the composite body (validateBodies).
  Inertia linkInertia(const urdf::Link& link) {
    Inertia I;
    if (!link.inertial) return I;
    const urdf::Inertial& in = *link.inertial;
    Matrix3 Ilocal;
    Ilocal << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!std::isfinite(in.mass) || !Ilocal.allFinite()) {
      fail("link '" + link.name + "': <inertial> has a value that is not a finite number");
    }
    checkOrigin(in.origin, "link '" + link.name + "'");
    if (!(in.mass <= kMaxMass) || !(Ilocal.cwiseAbs().maxCoeff() <= kMaxInertia)) {
      fail("link '" + link.name + "': <inertial> has a mass above " + number(kMaxMass) +
           " kg or an inertia above " + number(kMaxInertia) + " kg m^2");
    }
    if (in.mass < 0.0) {
      fail("link '" + link.name + "': <mass> is negative (" + number(in.mass) +
           " kg); give the link's real mass, or 0 for a frame without mass");
    }
    if (in.mass == 0.0) return I;
    const SE3 origin = toSE3(in.origin);
    I.mass = in.mass;
    I.com = origin.p;
    I.inertia_com = origin.R * Ilocal * origin.R.transpose();
    const detail::InertiaVerdict own = detail::checkInertia(I);
    if (own.issue != detail::InertiaIssue::None || in.mass < kPlaceholderMass) {
      doubtful_links_.push_back({link.name, in.mass, own});
    }
    return I;
  }

  void addFrame(const std::string& name, FrameType type, int body, const SE3& placement) {
    model_.frames.push_back({name, type, body, placement});
  }

  // Adds the root body for `link` and walks its subtree.
  void addRoot(const urdf::Link& link, RootJoint root) {
    Body b;
    b.name = link.name;
    b.joint_name = "root_joint";
    b.parent = -1;
    b.joint_type = root == RootJoint::FreeFlyer ? JointType::FreeFlyer : JointType::Fixed;
    b.nq = root == RootJoint::FreeFlyer ? 7 : 0;
    b.nv = root == RootJoint::FreeFlyer ? 6 : 0;
    b.inertia = linkInertia(link);
    model_.bodies.push_back(b);
    merged_links_.push_back({link.name});
    addFrame(link.name, FrameType::Body, 0, SE3::Identity());
    walkChildren(link, 0, SE3::Identity(), 1);
  }

  // Children of `link`, which rides on body `body` at placement `bMlink`, `depth` links below
  // the root.
  void walkChildren(const urdf::Link& link, int body, const SE3& bMlink, int depth) {
    // The walk recurses once per link: a chain of 20 000 links overflowed the stack (found with
    // fuzz_urdf). No robot is anywhere near this deep.
    if (depth > kMaxDepth) fail("the tree is deeper than " + std::to_string(kMaxDepth) + " links");
    for (const auto& joint : link.child_joints) {
      const urdf::LinkConstSharedPtr child = findLink(joint->child_link_name);
      checkOrigin(joint->parent_to_joint_origin_transform, "joint '" + joint->name + "'");
      const SE3 bMjoint = bMlink * toSE3(joint->parent_to_joint_origin_transform);
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          addFrame(joint->name, FrameType::Joint, body, bMjoint);
          addFrame(child->name, FrameType::Fixed, body, bMjoint);
          const Inertia own = linkInertia(*child);
          if (own.mass > 0.0) {
            model_.bodies[body].inertia = model_.bodies[body].inertia + own.transformed(bMjoint);
          }
          merged_links_[body].push_back(child->name);
          walkChildren(*child, body, bMjoint, depth + 1);
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC:
          addMovingBody(*joint, *child, body, bMjoint, depth + 1);
          break;
        case urdf::Joint::FLOATING:
        case urdf::Joint::PLANAR:
        default:
          fail("joint '" + joint->name +
               "': unsupported joint type (only revolute, continuous, prismatic and fixed "
               "joints are supported below the root)");
      }
    }
  }

  void addMovingBody(const urdf::Joint& joint, const urdf::Link& child, int parent,
                     const SE3& placement, int depth) {
    Body b;
    b.name = child.name;
    b.joint_name = joint.name;
    b.parent = parent;
    b.joint_type =
        joint.type == urdf::Joint::PRISMATIC ? JointType::Prismatic : JointType::Revolute;
    Vector3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
    // stableNorm: the plain norm of (1e200, 1e200, 0) overflows, and normalized() then gave a
    // zero axis (found with fuzz_urdf).
    if (!(axis.stableNorm() > 1e-9)) fail("joint '" + joint.name + "': <axis> has zero length");
    b.axis = axis.stableNormalized();
    b.placement = placement;
    b.nq = 1;
    b.nv = 1;
    b.inertia = linkInertia(child);
    const int index = static_cast<int>(model_.bodies.size());
    model_.bodies.push_back(b);
    merged_links_.push_back({child.name});

    double lower = -kInf, upper = kInf, velocity = kInf, effort = kInf;
    if (joint.limits) {
      if (joint.type != urdf::Joint::CONTINUOUS) {
        lower = joint.limits->lower;
        upper = joint.limits->upper;
        if (lower > upper) fail("joint '" + joint.name + "': <limit> lower exceeds upper");
      }
      if (joint.limits->velocity > 0.0) velocity = joint.limits->velocity;
      if (joint.limits->effort > 0.0) effort = joint.limits->effort;
    }
    joint_limits_.push_back({joint.name, lower, upper, velocity, effort});

    addFrame(joint.name, FrameType::Joint, index, SE3::Identity());
    addFrame(child.name, FrameType::Body, index, SE3::Identity());
    walkChildren(child, index, SE3::Identity(), depth);
    const bool leaf = static_cast<int>(model_.bodies.size()) == index + 1;
    if (leaf && !(model_.bodies[index].inertia.mass > 0.0)) {
      fail("link '" + child.name + "' moves (joint '" + joint.name +
           "') but has no inertia, nor fixed children with inertia: the mass matrix would be "
           "singular");
    }
  }

  // Judges each moving body's composite inertia (fails on an unphysical one, naming its links
  // and the numbers) and turns doubtful link inertias that the merge made harmless into
  // warnings on the model.
  void validateBodies() {
    for (std::size_t i = 0; i < model_.bodies.size(); ++i) {
      const Body& body = model_.bodies[i];
      const detail::InertiaVerdict v = detail::checkInertia(body.inertia);
      const std::string links = quotedList(merged_links_[i]);
      if (v.issue != detail::InertiaIssue::None) {
        std::string culprits;
        for (const auto& d : doubtful_links_) {
          if (d.verdict.issue == detail::InertiaIssue::None) continue;
          for (const auto& l : merged_links_[i]) {
            if (l == d.link)
              culprits += " link '" + l + "' alone has " + describeMoments(d.verdict) + ".";
          }
        }
        fail("body '" + body.name + "' (link" + (merged_links_[i].size() > 1 ? "s " : " ") + links +
             " moving together) has an inertia that is " + toString(v.issue) + ": mass " +
             number(body.inertia.mass) + " kg, " + describeMoments(v) + "." + culprits +
             " Fix the <inertial> of these links");
      }
      if (v.triangle_excess > 0.0) {
        model_.warnings.push_back("body '" + body.name + "': its " + describeMoments(v) +
                                  " miss the triangle inequality by " +
                                  number(100.0 * v.triangle_excess) +
                                  " % of the trace (taken as rounding in the file)");
      }
    }
    for (const auto& d : doubtful_links_) {
      const int body = bodyOfLink(d.link);
      const std::string into =
          model_.bodies[body].name == d.link
              ? "its composite body is valid"
              : "merged into body '" + model_.bodies[body].name + "', which is valid";
      const std::string what = d.mass < kPlaceholderMass
                                   ? "a placeholder inertia (mass " + number(d.mass) + " kg)"
                                   : "an inertia that is " + toString(d.verdict.issue) + " (" +
                                         describeMoments(d.verdict) + ")";
      model_.warnings.push_back("link '" + d.link + "' has " + what + "; " + into);
    }
  }

  int bodyOfLink(const std::string& link) const {
    for (std::size_t i = 0; i < merged_links_.size(); ++i) {
      for (const auto& l : merged_links_[i]) {
        if (l == link) return static_cast<int>(i);
      }
    }
    return 0;
  }

  urdf::LinkConstSharedPtr findLink(const std::string& name) const {
    auto link = urdf_->getLink(name);
    if (!link) fail("link '" + name + "' is referenced but not defined");
    return link;
  }

  struct JointLimit {
    std::string name;
    double lower, upper, velocity, effort;
  };

  struct DoubtfulLink {
    std::string link;
    double mass;
    detail::InertiaVerdict verdict;
  };

  const std::string& source_;
  Model& model_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::vector<JointLimit> joint_limits_;
  std::vector<std::vector<std::string>> merged_links_;  // per body: its link, then merged ones
  std::vector<DoubtfulLink> doubtful_links_;
};

void finalize(Model& model, const std::vector<TreeBuilder::JointLimit>& limits) {
  const int nb = model.nbodies();
  int iq = 0, iv = 0;
  for (auto& b : model.bodies) {
    b.idx_q = iq;
    b.idx_v = iv;
    iq += b.nq;
    iv += b.nv;
  }
  model.nq = iq;
  model.nv = iv;
  // Depth-first order makes each subtree contiguous: it ends at the next body that is not a
  // descendant.
  for (int i = nb - 1; i >= 0; --i) {
    int end = i + 1;
    while (end < nb) {
      int p = model.bodies[end].parent;
      while (p > i) p = model.bodies[p].parent;
      if (p != i) break;
      end = model.bodies[end].subtree_end;
    }
    model.bodies[i].subtree_end = end;
  }
  model.dof_parent.assign(model.nv, -1);
  model.dof_body.assign(model.nv, 0);
  for (int i = 0; i < nb; ++i) {
    const Body& b = model.bodies[i];
    const int parent_last = b.parent < 0 ? -1 : model.lastDofOnPath(b.parent);
    for (int k = 0; k < b.nv; ++k) {
      model.dof_parent[b.idx_v + k] = k == 0 ? parent_last : b.idx_v + k - 1;
      model.dof_body[b.idx_v + k] = i;
    }
  }
  const int nj = static_cast<int>(limits.size());
  model.joint_names.resize(nj);
  model.lower_position_limit.resize(nj);
  model.upper_position_limit.resize(nj);
  model.velocity_limit.resize(nj);
  model.effort_limit.resize(nj);
  for (int j = 0; j < nj; ++j) {
    model.joint_names[j] = limits[j].name;
    model.lower_position_limit[j] = limits[j].lower;
    model.upper_position_limit[j] = limits[j].upper;
    model.velocity_limit[j] = limits[j].velocity;
    model.effort_limit[j] = limits[j].effort;
  }
  model.armature = VectorX::Zero(model.nv);
}

Model build(const urdf::ModelInterfaceSharedPtr& urdf, const std::string& source, RootJoint root) {
  Model model;
  model.name = urdf->getName();
  model.source = source;
  model.root = root;
  TreeBuilder builder(source, model);
  builder.urdf_ = urdf;
  urdf::LinkConstSharedPtr base = urdf->getRoot();
  if (!base) builder.fail("no root link");
  // A "world" root link welded or floating to the robot's base: the base is the real root.
  if (base->name == "world") {
    if (base->child_joints.size() != 1) {
      builder.fail("link 'world' must have exactly one child joint (to the robot's base)");
    }
    const auto& j = base->child_joints.front();
    if (j->type != urdf::Joint::FIXED && j->type != urdf::Joint::FLOATING) {
      builder.fail("joint '" + j->name + "' from 'world' must be fixed or floating");
    }
    base = builder.findLink(j->child_link_name);
  }
  builder.addRoot(*base, root);
  builder.validateBodies();
  if (model.floating() && !(model.bodies[0].inertia.mass > 0.0) && model.nbodies() == 1) {
    builder.fail("floating base link '" + base->name + "' has no inertia");
  }
  finalize(model, builder.joint_limits_);
  if (!(totalMass(model) > 0.0)) builder.fail("the robot has no mass");
  return model;
}

}  // namespace

Model buildModelFromUrdfString(const std::string& xml, const std::string& source_name,
                               RootJoint root) {
  std::size_t links = 0;  // an upper bound: "<link" in a comment counts too
  for (auto at = xml.find("<link"); at != std::string::npos; at = xml.find("<link", at + 1)) {
    if (++links > kMaxLinks) {
      throw ModelError("URDF " + source_name + ": more than " + std::to_string(kMaxLinks) +
                       " links");
    }
  }
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) {
    throw ModelError("URDF " + source_name +
                     ": urdfdom could not parse it (its reason is printed above)");
  }
  return build(urdf, source_name, root);
}

Model buildModelFromUrdf(const std::string& path, RootJoint root) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ModelError("URDF " + path + ": no such file");
  }
  std::ifstream in(path);
  if (!in) throw ModelError("URDF " + path + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return buildModelFromUrdfString(text.str(), path, root);
}

}  // namespace quadmpc::dynamics
