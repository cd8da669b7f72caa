#pragma once
// Topic names on the wire. ROS 2 maps its topic `/name` to the DDS topic `rt/name`, so a ROS 2
// user sees these as /cmd_vel, /quadmpc/status and so on.
namespace quadmpc::dds::topics {

// Inputs of the daemon.
inline constexpr const char* kCmdVel = "rt/cmd_vel";
inline constexpr const char* kGaitCommand = "rt/quadmpc/gait_cmd";
inline constexpr const char* kEStop = "rt/quadmpc/estop";
inline constexpr const char* kImu = "rt/imu";
// Outputs of the daemon.
inline constexpr const char* kJointStates = "rt/joint_states";
inline constexpr const char* kOdometry = "rt/odom";
inline constexpr const char* kStatus = "rt/quadmpc/status";
inline constexpr const char* kPlan = "rt/quadmpc/plan";
// For RViz2 (viewer_writers.hpp): the URDF, the transforms, the plan as a path and markers.
inline constexpr const char* kRobotDescription = "rt/robot_description";
inline constexpr const char* kTf = "rt/tf";
inline constexpr const char* kPlanPath = "rt/quadmpc/plan/path";
inline constexpr const char* kPlanMarkers = "rt/quadmpc/plan/markers";

}  // namespace quadmpc::dds::topics
