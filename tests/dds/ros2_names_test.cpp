// The standard types must be the very types ROS 2 puts on the wire: same DDS type name, same
// serialized layout. ros2_reference/ros2_reference.idl spells out what ROS 2 generates; idlc
// compiles it in this test's build, and each production descriptor is compared against it:
//   - the type name, against a literal and against the reference (minus its wrapper module);
//   - size, alignment, flags and the full marshalling program (m_ops, which encodes every
//     member's type, offset, array bound and nesting);
//   - the XTypes minimal type identifier, a hash over member names, types and extensibility.
#include <gtest/gtest.h>

#include <quadmpc/dds/messages.hpp>
#include <quadmpc/dds/topic.hpp>
#include <quadmpc/dds/topic_names.hpp>

#include <ros2_reference.h>

#include <cstring>
#include <string>
#include <vector>

#include "support/child_process.hpp"

namespace quadmpc::dds {
namespace {

struct Pair {
  const char* ros_type;  // as ROS 2 users write it
  const char* dds_name;  // what ROS 2 registers with DDS
  const dds_topic_descriptor_t* ours;
  const dds_topic_descriptor_t* reference;
};

const std::vector<Pair>& pairs() {
  static const std::vector<Pair> all = {
      {"builtin_interfaces/msg/Time", "builtin_interfaces::msg::dds_::Time_",
       &builtin_interfaces_msg_dds__Time__desc,
       &ros2_reference_builtin_interfaces_msg_dds__Time__desc},
      {"std_msgs/msg/Header", "std_msgs::msg::dds_::Header_", &std_msgs_msg_dds__Header__desc,
       &ros2_reference_std_msgs_msg_dds__Header__desc},
      {"geometry_msgs/msg/Vector3", "geometry_msgs::msg::dds_::Vector3_",
       &geometry_msgs_msg_dds__Vector3__desc, &ros2_reference_geometry_msgs_msg_dds__Vector3__desc},
      {"geometry_msgs/msg/Point", "geometry_msgs::msg::dds_::Point_",
       &geometry_msgs_msg_dds__Point__desc, &ros2_reference_geometry_msgs_msg_dds__Point__desc},
      {"geometry_msgs/msg/Quaternion", "geometry_msgs::msg::dds_::Quaternion_",
       &geometry_msgs_msg_dds__Quaternion__desc,
       &ros2_reference_geometry_msgs_msg_dds__Quaternion__desc},
      {"geometry_msgs/msg/Pose", "geometry_msgs::msg::dds_::Pose_",
       &geometry_msgs_msg_dds__Pose__desc, &ros2_reference_geometry_msgs_msg_dds__Pose__desc},
      {"geometry_msgs/msg/PoseWithCovariance", "geometry_msgs::msg::dds_::PoseWithCovariance_",
       &geometry_msgs_msg_dds__PoseWithCovariance__desc,
       &ros2_reference_geometry_msgs_msg_dds__PoseWithCovariance__desc},
      {"geometry_msgs/msg/Twist", "geometry_msgs::msg::dds_::Twist_",
       &geometry_msgs_msg_dds__Twist__desc, &ros2_reference_geometry_msgs_msg_dds__Twist__desc},
      {"geometry_msgs/msg/TwistWithCovariance", "geometry_msgs::msg::dds_::TwistWithCovariance_",
       &geometry_msgs_msg_dds__TwistWithCovariance__desc,
       &ros2_reference_geometry_msgs_msg_dds__TwistWithCovariance__desc},
      {"sensor_msgs/msg/Imu", "sensor_msgs::msg::dds_::Imu_", &sensor_msgs_msg_dds__Imu__desc,
       &ros2_reference_sensor_msgs_msg_dds__Imu__desc},
      {"sensor_msgs/msg/JointState", "sensor_msgs::msg::dds_::JointState_",
       &sensor_msgs_msg_dds__JointState__desc,
       &ros2_reference_sensor_msgs_msg_dds__JointState__desc},
      {"nav_msgs/msg/Odometry", "nav_msgs::msg::dds_::Odometry_", &nav_msgs_msg_dds__Odometry__desc,
       &ros2_reference_nav_msgs_msg_dds__Odometry__desc},
      {"builtin_interfaces/msg/Duration", "builtin_interfaces::msg::dds_::Duration_",
       &builtin_interfaces_msg_dds__Duration__desc,
       &ros2_reference_builtin_interfaces_msg_dds__Duration__desc},
      {"std_msgs/msg/String", "std_msgs::msg::dds_::String_", &std_msgs_msg_dds__String__desc,
       &ros2_reference_std_msgs_msg_dds__String__desc},
      {"std_msgs/msg/ColorRGBA", "std_msgs::msg::dds_::ColorRGBA_",
       &std_msgs_msg_dds__ColorRGBA__desc, &ros2_reference_std_msgs_msg_dds__ColorRGBA__desc},
      {"geometry_msgs/msg/PoseStamped", "geometry_msgs::msg::dds_::PoseStamped_",
       &geometry_msgs_msg_dds__PoseStamped__desc,
       &ros2_reference_geometry_msgs_msg_dds__PoseStamped__desc},
      {"geometry_msgs/msg/Transform", "geometry_msgs::msg::dds_::Transform_",
       &geometry_msgs_msg_dds__Transform__desc,
       &ros2_reference_geometry_msgs_msg_dds__Transform__desc},
      {"geometry_msgs/msg/TransformStamped", "geometry_msgs::msg::dds_::TransformStamped_",
       &geometry_msgs_msg_dds__TransformStamped__desc,
       &ros2_reference_geometry_msgs_msg_dds__TransformStamped__desc},
      {"nav_msgs/msg/Path", "nav_msgs::msg::dds_::Path_", &nav_msgs_msg_dds__Path__desc,
       &ros2_reference_nav_msgs_msg_dds__Path__desc},
      {"tf2_msgs/msg/TFMessage", "tf2_msgs::msg::dds_::TFMessage_",
       &tf2_msgs_msg_dds__TFMessage__desc, &ros2_reference_tf2_msgs_msg_dds__TFMessage__desc},
      {"sensor_msgs/msg/CompressedImage", "sensor_msgs::msg::dds_::CompressedImage_",
       &sensor_msgs_msg_dds__CompressedImage__desc,
       &ros2_reference_sensor_msgs_msg_dds__CompressedImage__desc},
      {"visualization_msgs/msg/UVCoordinate", "visualization_msgs::msg::dds_::UVCoordinate_",
       &visualization_msgs_msg_dds__UVCoordinate__desc,
       &ros2_reference_visualization_msgs_msg_dds__UVCoordinate__desc},
      {"visualization_msgs/msg/MeshFile", "visualization_msgs::msg::dds_::MeshFile_",
       &visualization_msgs_msg_dds__MeshFile__desc,
       &ros2_reference_visualization_msgs_msg_dds__MeshFile__desc},
      {"visualization_msgs/msg/Marker", "visualization_msgs::msg::dds_::Marker_",
       &visualization_msgs_msg_dds__Marker__desc,
       &ros2_reference_visualization_msgs_msg_dds__Marker__desc},
      {"visualization_msgs/msg/MarkerArray", "visualization_msgs::msg::dds_::MarkerArray_",
       &visualization_msgs_msg_dds__MarkerArray__desc,
       &ros2_reference_visualization_msgs_msg_dds__MarkerArray__desc},
  };
  return all;
}

// ROS 2's rule: pkg/msg/Name becomes pkg::msg::dds_::Name_.
std::string dds_type_name_for(const std::string& ros_type) {
  const auto first = ros_type.find('/');
  const auto second = ros_type.find('/', first + 1);
  return ros_type.substr(0, first) + "::" + ros_type.substr(first + 1, second - first - 1) +
         "::dds_::" + ros_type.substr(second + 1) + "_";
}

// The minimal TypeIdentifier is the first EK_MINIMAL (0xf1) hash in the serialized
// TypeInformation: DHEADER, member header and length, two more DHEADERs, then 0xf1 + 14 bytes.
std::vector<unsigned char> minimal_type_hash(const dds_topic_descriptor_t& d) {
  constexpr std::size_t kOffset = 20;
  EXPECT_GE(d.type_information.sz, kOffset + 15);
  EXPECT_EQ(d.type_information.data[kOffset], 0xf1) << d.m_typename;
  return {d.type_information.data + kOffset, d.type_information.data + kOffset + 15};
}

TEST(Ros2Names, TypeNamesFollowTheRos2Rule) {
  for (const Pair& p : pairs()) {
    EXPECT_STREQ(p.ours->m_typename, p.dds_name);
    EXPECT_EQ(dds_type_name_for(p.ros_type), p.dds_name);
    EXPECT_EQ(std::string(p.reference->m_typename), std::string("ros2_reference::") + p.dds_name);
  }
}

TEST(Ros2Names, LayoutsMatchTheRos2GeneratedIdl) {
  for (const Pair& p : pairs()) {
    SCOPED_TRACE(p.ros_type);
    EXPECT_EQ(p.ours->m_size, p.reference->m_size);
    EXPECT_EQ(p.ours->m_align, p.reference->m_align);
    EXPECT_EQ(p.ours->m_flagset, p.reference->m_flagset);
    EXPECT_EQ(p.ours->m_nkeys, 0u);  // ROS 2 messages are keyless
    ASSERT_EQ(p.ours->m_nops, p.reference->m_nops);
    const std::vector<std::uint32_t> ours(p.ours->m_ops, p.ours->m_ops + p.ours->m_nops);
    const std::vector<std::uint32_t> ref(p.reference->m_ops,
                                         p.reference->m_ops + p.reference->m_nops);
    EXPECT_EQ(ours, ref);
    EXPECT_EQ(minimal_type_hash(*p.ours), minimal_type_hash(*p.reference));
  }
}

TEST(Ros2Names, ComparisonCanTellTypesApart) {
  // Point and Vector3 have identical layouts and member names, but Twist and Pose do not: the
  // checks above are sharp enough to notice.
  EXPECT_EQ(minimal_type_hash(geometry_msgs_msg_dds__Point__desc),
            minimal_type_hash(geometry_msgs_msg_dds__Vector3__desc));
  EXPECT_NE(minimal_type_hash(geometry_msgs_msg_dds__Twist__desc),
            minimal_type_hash(geometry_msgs_msg_dds__Pose__desc));
  const auto ops = [](const dds_topic_descriptor_t& d) {
    return std::vector<std::uint32_t>(d.m_ops, d.m_ops + d.m_nops);
  };
  EXPECT_NE(ops(geometry_msgs_msg_dds__Quaternion__desc),
            ops(geometry_msgs_msg_dds__Vector3__desc));
  EXPECT_NE(ops(sensor_msgs_msg_dds__Imu__desc), ops(nav_msgs_msg_dds__Odometry__desc));
}

TEST(Ros2Names, TraitsCarryTheRosNames) {
  EXPECT_EQ(dds_type_name_for(MessageTraits<msg::Twist>::kRosName),
            MessageTraits<msg::Twist>::descriptor()->m_typename);
  EXPECT_EQ(dds_type_name_for(MessageTraits<msg::Imu>::kRosName),
            MessageTraits<msg::Imu>::descriptor()->m_typename);
  EXPECT_EQ(dds_type_name_for(MessageTraits<msg::JointState>::kRosName),
            MessageTraits<msg::JointState>::descriptor()->m_typename);
  EXPECT_EQ(dds_type_name_for(MessageTraits<msg::Odometry>::kRosName),
            MessageTraits<msg::Odometry>::descriptor()->m_typename);
  EXPECT_EQ(dds_type_name_for(MessageTraits<msg::Status>::kRosName),
            MessageTraits<msg::Status>::descriptor()->m_typename);
  EXPECT_STREQ(MessageTraits<msg::GaitCommand>::descriptor()->m_typename,
               "quadmpc_msgs::msg::dds_::GaitCommand_");
}

TEST(Ros2Names, TopicNamesAreRos2TopicsWithTheRtPrefix) {
  // ROS 2 maps topic /name to DDS topic rt/name.
  const auto dds_topic = [](const std::string& ros_topic) { return "rt" + ros_topic; };
  EXPECT_EQ(topics::kCmdVel, dds_topic("/cmd_vel"));
  EXPECT_EQ(topics::kImu, dds_topic("/imu"));
  EXPECT_EQ(topics::kJointStates, dds_topic("/joint_states"));
  EXPECT_EQ(topics::kOdometry, dds_topic("/odom"));
  EXPECT_EQ(topics::kGaitCommand, dds_topic("/quadmpc/gait_cmd"));
  EXPECT_EQ(topics::kEStop, dds_topic("/quadmpc/estop"));
  EXPECT_EQ(topics::kStatus, dds_topic("/quadmpc/status"));
  EXPECT_EQ(topics::kPlan, dds_topic("/quadmpc/plan"));
}

TEST(Ros2Names, LiveTopicRegistersTheRos2TypeName) {
  Participant participant(static_cast<dds_domainid_t>(quadmpc::test::unique_domain_id()));
  Topic<msg::Twist> topic(participant, topics::kCmdVel);
  char type_name[128];
  ASSERT_GE(dds_get_type_name(topic.handle(), type_name, sizeof type_name), 0);
  EXPECT_STREQ(type_name, "geometry_msgs::msg::dds_::Twist_");
  char topic_name[128];
  ASSERT_GE(dds_get_name(topic.handle(), topic_name, sizeof topic_name), 0);
  EXPECT_STREQ(topic_name, "rt/cmd_vel");
}

}  // namespace
}  // namespace quadmpc::dds
