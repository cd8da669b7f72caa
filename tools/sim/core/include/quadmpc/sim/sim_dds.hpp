#pragma once
// The simulator on DDS: the IMU on rt/imu (sensor_msgs/Imu, as a ROS 2 IMU driver publishes
// it), the ground truth on rt/quadmpc/sim/ground_truth (quadmpc_msgs/GroundTruth: the CSV's
// conventions, plus the feet's contact forces), and the scenario's commands on the daemon's
// command topics.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "quadmpc/dds/messages.hpp"
#include "quadmpc/dds/reader.hpp"
#include "quadmpc/dds/writer.hpp"
#include "quadmpc/sim/imu_model.hpp"
#include "quadmpc/sim/scenario.hpp"
#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {

inline constexpr const char* kGroundTruthTopic = "rt/quadmpc/sim/ground_truth";

class ImuPublisher {
 public:
  ImuPublisher(const dds::Participant& participant, std::string frame_id);
  // Covariances: the configured white-noise variances on the diagonals.
  dds::Status publish(std::int64_t stamp_ns, const ImuReading& reading, const ImuSettings& noise);

 private:
  dds::Topic<dds::msg::Imu> topic_;
  dds::Writer<dds::msg::Imu> writer_;
  std::string frame_id_;
};

class GroundTruthPublisher {
 public:
  // feet: the names of truth.foot_forces' entries, in order.
  GroundTruthPublisher(const dds::Participant& participant, std::string child_frame_id,
                       std::vector<std::string> feet);
  dds::Status publish(std::int64_t stamp_ns, const GroundTruth& truth);

 private:
  dds::Topic<dds::msg::GroundTruth> topic_;
  dds::Writer<dds::msg::GroundTruth> writer_;
  std::string frame_id_ = "world";
  std::string child_frame_id_;
  std::vector<std::string> feet_;
  std::vector<char*> foot_pointers_;
  std::vector<dds::msg::Vector3> forces_;
};

// Sends scenario commands reliably, the way quadmpc-ctl does.
class DdsCommandSink : public CommandSink {
 public:
  explicit DdsCommandSink(const dds::Participant& participant);
  void gait_command(const dds::GaitParameters& gait, const dds::Velocity& velocity) override;
  void cmd_vel(const dds::Velocity& velocity) override;
  void estop(bool engage, const std::string& reason) override;

 private:
  dds::Topic<dds::msg::GaitCommand> gait_topic_;
  dds::Writer<dds::msg::GaitCommand> gait_writer_;
  dds::Topic<dds::msg::Twist> twist_topic_;
  dds::Writer<dds::msg::Twist> twist_writer_;
  dds::Topic<dds::msg::EStop> estop_topic_;
  dds::Writer<dds::msg::EStop> estop_writer_;
};

// What the live view's caption says about the controller: the daemon's newest rt/quadmpc/status.
struct ControllerReport {
  std::string mode;                        // "stand", "locomote", ...; empty: nothing heard
  std::optional<Eigen::Vector3d> command;  // the command in force: vx, vy, yaw rate
  std::optional<double> solver_rate_hz;
  // The newest plan (rt/quadmpc/plan), in the daemon's odom frame: the trunk's path over the
  // horizon and the footholds (where a foot stands at knot 0 or touches down later). Empty:
  // no plan heard within 1 s.
  std::vector<Eigen::Vector3d> plan_base, plan_footholds;
};

class ControllerStatusListener {
 public:
  explicit ControllerStatusListener(const dds::Participant& participant);
  // Takes what arrived since the last call; a status or plan older than 1 s counts as nothing
  // heard.
  const ControllerReport& poll();

 private:
  void takePlan(std::int64_t now_ns);

  dds::Topic<dds::msg::Status> topic_;
  dds::Reader<dds::msg::Status> reader_;
  dds::Sample<dds::msg::Status> sample_;
  dds::Topic<dds::msg::Plan> plan_topic_;
  dds::Reader<dds::msg::Plan> plan_reader_;
  dds::Sample<dds::msg::Plan> plan_sample_;
  ControllerReport report_;
  std::int64_t heard_ns_ = 0, plan_heard_ns_ = 0;
};

}  // namespace quadmpc::sim
