#pragma once
// The generated C types (from transport/dds/idl) and, for each, the traits the typed layer needs:
// its Cyclone topic descriptor and the ROS 2 name of the message (`pkg/msg/Name`).
#include <builtin_interfaces.h>
#include <geometry_msgs.h>
#include <nav_msgs.h>
#include <quadmpc_msgs.h>
#include <sensor_msgs.h>
#include <std_msgs.h>
#include <tf2_msgs.h>
#include <visualization_msgs.h>

namespace quadmpc::dds {

namespace msg {
using Time = builtin_interfaces_msg_dds__Time_;
using Header = std_msgs_msg_dds__Header_;
using Vector3 = geometry_msgs_msg_dds__Vector3_;
using Point = geometry_msgs_msg_dds__Point_;
using Quaternion = geometry_msgs_msg_dds__Quaternion_;
using Pose = geometry_msgs_msg_dds__Pose_;
using PoseWithCovariance = geometry_msgs_msg_dds__PoseWithCovariance_;
using Twist = geometry_msgs_msg_dds__Twist_;
using TwistWithCovariance = geometry_msgs_msg_dds__TwistWithCovariance_;
using Imu = sensor_msgs_msg_dds__Imu_;
using JointState = sensor_msgs_msg_dds__JointState_;
using Odometry = nav_msgs_msg_dds__Odometry_;
using GaitCommand = quadmpc_msgs_msg_dds__GaitCommand_;
using EStop = quadmpc_msgs_msg_dds__EStop_;
using MotorStatus = quadmpc_msgs_msg_dds__MotorStatus_;
using BusStatus = quadmpc_msgs_msg_dds__BusStatus_;
using Status = quadmpc_msgs_msg_dds__Status_;
using Plan = quadmpc_msgs_msg_dds__Plan_;
using GroundTruth = quadmpc_msgs_msg_dds__GroundTruth_;  // quadmpc-sim's ground truth
// For RViz2: the robot's URDF, the transforms, the plan as a path and as markers.
using String = std_msgs_msg_dds__String_;
using ColorRGBA = std_msgs_msg_dds__ColorRGBA_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using TransformStamped = geometry_msgs_msg_dds__TransformStamped_;
using TFMessage = tf2_msgs_msg_dds__TFMessage_;
using Path = nav_msgs_msg_dds__Path_;
using Marker = visualization_msgs_msg_dds__Marker_;
using MarkerArray = visualization_msgs_msg_dds__MarkerArray_;
}  // namespace msg

// Specialised below for every type that can be a topic's type.
template <class T>
struct MessageTraits;

#define QUADMPC_DDS_MESSAGE(Type, desc, ros_name)                         \
  template <>                                                             \
  struct MessageTraits<Type> {                                            \
    static const dds_topic_descriptor_t* descriptor() { return &::desc; } \
    static constexpr const char* kRosName = ros_name;                     \
  }

QUADMPC_DDS_MESSAGE(msg::Twist, geometry_msgs_msg_dds__Twist__desc, "geometry_msgs/msg/Twist");
QUADMPC_DDS_MESSAGE(msg::Imu, sensor_msgs_msg_dds__Imu__desc, "sensor_msgs/msg/Imu");
QUADMPC_DDS_MESSAGE(msg::JointState, sensor_msgs_msg_dds__JointState__desc,
                    "sensor_msgs/msg/JointState");
QUADMPC_DDS_MESSAGE(msg::Odometry, nav_msgs_msg_dds__Odometry__desc, "nav_msgs/msg/Odometry");
QUADMPC_DDS_MESSAGE(msg::GaitCommand, quadmpc_msgs_msg_dds__GaitCommand__desc,
                    "quadmpc_msgs/msg/GaitCommand");
QUADMPC_DDS_MESSAGE(msg::EStop, quadmpc_msgs_msg_dds__EStop__desc, "quadmpc_msgs/msg/EStop");
QUADMPC_DDS_MESSAGE(msg::Status, quadmpc_msgs_msg_dds__Status__desc, "quadmpc_msgs/msg/Status");
QUADMPC_DDS_MESSAGE(msg::Plan, quadmpc_msgs_msg_dds__Plan__desc, "quadmpc_msgs/msg/Plan");
QUADMPC_DDS_MESSAGE(msg::GroundTruth, quadmpc_msgs_msg_dds__GroundTruth__desc,
                    "quadmpc_msgs/msg/GroundTruth");

QUADMPC_DDS_MESSAGE(msg::String, std_msgs_msg_dds__String__desc, "std_msgs/msg/String");
QUADMPC_DDS_MESSAGE(msg::TFMessage, tf2_msgs_msg_dds__TFMessage__desc, "tf2_msgs/msg/TFMessage");
QUADMPC_DDS_MESSAGE(msg::Path, nav_msgs_msg_dds__Path__desc, "nav_msgs/msg/Path");
QUADMPC_DDS_MESSAGE(msg::MarkerArray, visualization_msgs_msg_dds__MarkerArray__desc,
                    "visualization_msgs/msg/MarkerArray");

#undef QUADMPC_DDS_MESSAGE

}  // namespace quadmpc::dds
