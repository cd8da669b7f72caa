// What robot descriptions in the field contain, and how the loader judges inertias: on the
// composite body a moving joint carries, after fixed links are merged, not link by link.
// tests/dynamics/fixtures/field_patterns.urdf carries every pattern at once; the inline robots
// below each isolate one.
#include <gtest/gtest.h>

#include <cmath>

#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/dynamics/urdf.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;

namespace {

std::string inertial(double mass, const std::string& inertia, const std::string& origin = "") {
  return "<inertial>" + origin + "<mass value='" + std::to_string(mass) + "'/><inertia " + inertia +
         "/></inertial>";
}

const char* const kBoxInertia = "ixx='0.1' iyy='0.2' izz='0.25' ixy='0' ixz='0' iyz='0'";
const char* const kSmallInertia = "ixx='0.01' iyy='0.01' izz='0.01' ixy='0' ixz='0' iyz='0'";
// The KDL-era placeholder: mass 1e-6 and every entry 1e-6, a rank-one matrix.
const char* const kPlaceholder =
    "<inertial><mass value='1e-06'/><inertia ixx='1e-06' iyy='1e-06' izz='1e-06' ixy='1e-06' "
    "ixz='1e-06' iyz='1e-06'/></inertial>";

std::string revolute(const std::string& name, const std::string& parent, const std::string& child,
                     const std::string& axis = "0 1 0") {
  return "<joint name='" + name + "' type='revolute'><parent link='" + parent + "'/><child link='" +
         child + "'/><origin xyz='0 0 -0.2'/><axis xyz='" + axis +
         "'/><limit lower='-2' upper='2' effort='10' velocity='20'/></joint>";
}

std::string fixed(const std::string& name, const std::string& parent, const std::string& child) {
  return "<joint name='" + name + "' type='fixed'><parent link='" + parent + "'/><child link='" +
         child + "'/><origin xyz='0.05 0 0'/></joint>";
}

std::string robot(const std::string& body) {
  return "<robot name='t'>" + body + "</robot>";
}

std::string error(const std::string& xml) {
  try {
    qd::buildModelFromUrdfString(xml, "test.urdf");
  } catch (const qd::ModelError& e) {
    return e.what();
  }
  return "";
}

bool anyWarningMentions(const qd::Model& m, const std::string& a, const std::string& b) {
  for (const auto& w : m.warnings) {
    if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
  }
  return false;
}

TEST(UrdfFieldPatterns, TheFixtureWithEveryPatternLoads) {
  const qd::Model m = qd::buildModelFromUrdf(
      quadmpc::test::source_path("tests/dynamics/fixtures/field_patterns.urdf"));
  EXPECT_EQ(m.nj(), 12);
  EXPECT_EQ(m.nbodies(), 13);  // the base and 12 leg bodies: every fixed link merged
  // trunk 6.4 + 4 × (hip 0.68 + thigh 1.01 + shank 0.17 + foot 0.06) + the 1e-6 placeholder.
  EXPECT_NEAR(qd::totalMass(m), 6.4 + 4 * 1.92 + 1e-6, 1e-9);
  EXPECT_NEAR(m.bodies[0].inertia.mass, 6.4 + 1e-6, 1e-12);
  for (const char* frame :
       {"trunk", "imu_link", "camera_link", "camera_optical_frame", "LF_shoulder", "RH_foot"}) {
    EXPECT_TRUE(m.hasFrame(frame)) << frame;
  }
  // Continuous hips have no position limits but keep their velocity and effort.
  const int lf_haa = m.jointId("LF_HAA");
  EXPECT_TRUE(std::isinf(m.lower_position_limit[lf_haa]));
  EXPECT_TRUE(std::isinf(m.upper_position_limit[lf_haa]));
  EXPECT_EQ(m.velocity_limit[lf_haa], 30.0);
  // Placeholder limits are loaded as written (the set-up tool judges whether they are real).
  const int lh_haa = m.jointId("LH_HAA");
  EXPECT_EQ(m.upper_position_limit[lh_haa], 10.0);
  EXPECT_EQ(m.effort_limit[lh_haa], 1000.0);
  EXPECT_TRUE(anyWarningMentions(m, "'base'", "placeholder"))
      << ::testing::PrintToString(m.warnings);
}

TEST(UrdfFieldPatterns, AKneeAxisPointingTheOtherWayMirrorsTheAngle) {
  auto leg = [](const std::string& axis) {
    return robot("<link name='base'>" + inertial(2.0, kBoxInertia) + "</link><link name='shank'>" +
                 inertial(0.3, kSmallInertia, "<origin xyz='0 0 -0.1'/>") +
                 "</link><link name='foot'/>" + revolute("knee", "base", "shank", axis) +
                 fixed("ankle", "shank", "foot"));
  };
  const qd::Model plus = qd::buildModelFromUrdfString(leg("0 1 0"), "plus.urdf");
  const qd::Model minus = qd::buildModelFromUrdfString(leg("0 -1 0"), "minus.urdf");
  qd::Data dp(plus), dm(minus);
  qd::VectorX q = qd::VectorX::Zero(8);
  q[6] = 1.0;  // unit quaternion (x y z w)
  q[7] = 0.7;
  qd::forwardKinematics(plus, dp, q);
  q[7] = -0.7;
  qd::forwardKinematics(minus, dm, q);
  const auto a = qd::updateFramePlacement(plus, dp, plus.frameId("foot")).p;
  const auto b = qd::updateFramePlacement(minus, dm, minus.frameId("foot")).p;
  EXPECT_LT((a - b).norm(), 1e-12);
  EXPECT_GT((a - qd::Vector3(0.05, 0.0, -0.2)).norm(), 0.02);  // the knee did bend
}

TEST(UrdfInertiaValidation, APlaceholderMergedIntoARealTrunkPasses) {
  const std::string xml =
      robot("<link name='base'>" + std::string(kPlaceholder) + "</link><link name='trunk'>" +
            inertial(5.0, kBoxInertia) + "</link><link name='leg'>" + inertial(0.5, kSmallInertia) +
            "</link>" + fixed("weld", "base", "trunk") + revolute("hip", "trunk", "leg"));
  const qd::Model m = qd::buildModelFromUrdfString(xml, "test.urdf");
  EXPECT_NEAR(m.bodies[0].inertia.mass, 5.0 + 1e-6, 1e-12);
  EXPECT_TRUE(anyWarningMentions(m, "'base'", "placeholder"));
}

TEST(UrdfInertiaValidation, APlaceholderAloneOnAMovingBodyFailsNamingIt) {
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='leg'>" +
            kPlaceholder + "</link>" + revolute("hip", "base", "leg"));
  const std::string what = error(xml);
  EXPECT_NE(what.find("'leg'"), std::string::npos) << what;
  EXPECT_NE(what.find("triangle"), std::string::npos) << what;
}

TEST(UrdfInertiaValidation, MasslessFixedLinksAreFine) {
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='leg'>" +
            inertial(0.5, kSmallInertia) +
            "</link><link name='imu'><inertial><mass value='0'/><inertia ixx='0' iyy='0' izz='0' "
            "ixy='0' ixz='0' iyz='0'/></inertial></link><link name='cam'/>" +
            revolute("hip", "base", "leg") + fixed("imu_joint", "base", "imu") +
            fixed("cam_joint", "leg", "cam"));
  const qd::Model m = qd::buildModelFromUrdfString(xml, "test.urdf");
  EXPECT_TRUE(m.hasFrame("imu"));
  EXPECT_TRUE(m.hasFrame("cam"));
  EXPECT_TRUE(m.warnings.empty()) << ::testing::PrintToString(m.warnings);
}

TEST(UrdfInertiaValidation, AnUnphysicalLinkMadeHarmlessByTheMergeIsAWarning) {
  // A bracket with a negative moment, welded to a trunk whose inertia dominates.
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='bracket'>" +
            inertial(0.05, "ixx='1e-4' iyy='-1e-4' izz='1e-4' ixy='0' ixz='0' iyz='0'") +
            "</link><link name='leg'>" + inertial(0.5, kSmallInertia) + "</link>" +
            fixed("bolt", "base", "bracket") + revolute("hip", "base", "leg"));
  const qd::Model m = qd::buildModelFromUrdfString(xml, "test.urdf");
  EXPECT_TRUE(anyWarningMentions(m, "'bracket'", "merged into body 'base'"))
      << ::testing::PrintToString(m.warnings);
}

TEST(UrdfInertiaValidation, ANonPositiveCompositeFailsNamingEveryLinkAndTheNumbers) {
  // The shank's negative moment outweighs what the welded foot adds.
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='shank'>" +
            inertial(0.5, "ixx='0.01' iyy='-0.02' izz='0.01' ixy='0' ixz='0' iyz='0'") +
            "</link><link name='foot'>" +
            inertial(0.01, "ixx='1e-6' iyy='1e-6' izz='1e-6' ixy='0' ixz='0' iyz='0'") + "</link>" +
            revolute("knee", "base", "shank") + fixed("ankle", "shank", "foot"));
  const std::string what = error(xml);
  EXPECT_NE(what.find("test.urdf"), std::string::npos) << what;
  EXPECT_NE(what.find("'shank', 'foot'"), std::string::npos) << what;
  EXPECT_NE(what.find("positive semidefinite"), std::string::npos) << what;
  EXPECT_NE(what.find("principal moments -0.02"), std::string::npos) << what;
  EXPECT_NE(what.find("link 'shank' alone has"), std::string::npos) << what;
}

TEST(UrdfInertiaValidation, TheTriangleInequalityIsEnforcedOnMovingBodies) {
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='disk'>" +
            inertial(1.0, "ixx='0.01' iyy='0.01' izz='0.05' ixy='0' ixz='0' iyz='0'") + "</link>" +
            revolute("spin", "base", "disk"));
  const std::string what = error(xml);
  EXPECT_NE(what.find("'disk'"), std::string::npos) << what;
  EXPECT_NE(what.find("triangle inequality"), std::string::npos) << what;
}

TEST(UrdfInertiaValidation, ARoundingLevelTriangleMissIsAWarning) {
  // A thin disk printed with four digits: 0.0100 + 0.0100 < 0.020001.
  const std::string xml =
      robot("<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='disk'>" +
            inertial(1.0, "ixx='0.0100' iyy='0.0100' izz='0.020001' ixy='0' ixz='0' iyz='0'") +
            "</link>" + revolute("spin", "base", "disk"));
  const qd::Model m = qd::buildModelFromUrdfString(xml, "test.urdf");
  EXPECT_TRUE(anyWarningMentions(m, "'disk'", "rounding")) << ::testing::PrintToString(m.warnings);
}

TEST(UrdfInertiaValidation, ANegativeMassFailsNamingTheLink) {
  const std::string xml = robot(
      "<link name='base'>" + inertial(5.0, kBoxInertia) + "</link><link name='leg'>" +
      inertial(0.5, kSmallInertia) + "</link><link name='weight'>" + inertial(-0.2, kSmallInertia) +
      "</link>" + revolute("hip", "base", "leg") + fixed("bolt", "leg", "weight"));
  const std::string what = error(xml);
  EXPECT_NE(what.find("'weight'"), std::string::npos) << what;
  EXPECT_NE(what.find("negative"), std::string::npos) << what;
}

}  // namespace

// Found with fuzz_urdf: an axis whose plain norm overflows loaded as a zero axis, and numbers no
// robot has (a joint 1e308 m out, a 1e308 kg link) gave a non-finite mass matrix.
TEST(UrdfNumbers, AHugeAxisIsNormalizedWithoutOverflow) {
  const qd::Model m = qd::buildModelFromUrdfString(
      robot("<link name='base'>" + inertial(2.0, kBoxInertia) + "</link><link name='shank'>" +
            inertial(0.3, kSmallInertia) + "</link>" +
            revolute("knee", "base", "shank", "1e200 1e200 0")),
      "test.urdf");
  EXPECT_NEAR(m.bodies[1].axis.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(m.bodies[1].axis.y(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(m.bodies[1].axis.z(), 0.0);
}

TEST(UrdfNumbers, LengthsAndMassesNoRobotHasAreErrors) {
  const std::string base = "<link name='base'>" + inertial(2.0, kBoxInertia) + "</link>";
  const std::string joint_far =
      "<joint name='far' type='fixed'><parent link='base'/><child link='tip'/>"
      "<origin xyz='1e308 0 0'/></joint><link name='tip'/>";
  EXPECT_NE(error(robot(base + joint_far)).find("joint 'far': <origin> xyz 1e+308 m is beyond"),
            std::string::npos)
      << error(robot(base + joint_far));
  const std::string heavy = "<link name='base'><inertial><mass value='1e308'/><inertia " +
                            std::string(kBoxInertia) + "/></inertial></link>";
  EXPECT_NE(error(robot(heavy)).find("link 'base': <inertial> has a mass above"), std::string::npos)
      << error(robot(heavy));
  const std::string far_com =
      "<link name='base'>" + inertial(2.0, kBoxInertia, "<origin xyz='0 0 -1e200'/>") + "</link>";
  EXPECT_NE(error(robot(far_com)).find("link 'base': <origin> xyz -1e+200 m"), std::string::npos)
      << error(robot(far_com));
}

// A chain of n fixed links.
std::string chain(int n) {
  std::string body = "<link name='l0'>" + inertial(1.0, kBoxInertia) + "</link>";
  for (int i = 1; i < n; ++i) {
    // append, not "l" + …: GCC 12 warns falsely (-Wrestrict) on that operator+.
    const std::string l = std::string("l").append(std::to_string(i));
    const std::string parent = std::string("l").append(std::to_string(i - 1));
    body += "<link name='" + l + "'/><joint name='j" + l + "' type='fixed'><parent link='" +
            parent + "'/><child link='" + l + "'/></joint>";
  }
  return robot(body);
}

// Found with fuzz_urdf: the walk recursed once per link, and a chain of 20 000 fixed links
// overflowed the stack (a segfault in a Release build too); urdfdom did the same at 200 000.
TEST(UrdfNumbers, DeepAndHugeTreesAreErrors) {
  EXPECT_FALSE(error(chain(20000)).empty());
  EXPECT_NE(error(chain(5000)).find("the tree is deeper than 1000 links"), std::string::npos);
  EXPECT_NE(error(chain(200000)).find("more than 10000 links"), std::string::npos);
}
