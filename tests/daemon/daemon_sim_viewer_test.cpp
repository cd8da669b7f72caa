// What RViz2 sees of quadmpcd, checked by an independent subscriber: its readers use the ROS 2
// types as tests/dds/ros2_reference/ros2_reference.idl writes them from the ROS 2 message
// definitions (not the project's headers), under the names ROS 2 registers. quadmpcd and
// quadmpc-sim run as processes; each topic's content is held against the simulator's ground
// truth: /robot_description is the URDF, /tf puts the trunk where the simulator has it and every
// foot on the floor, the plan's path starts at the trunk and its footholds lie on the floor.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>
#include <ros2_reference.h>
#include <Eigen/Geometry>

#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

// A reader of `topic` with a reference descriptor registered under ROS 2's own type name.
class ReferenceReader {
 public:
  ReferenceReader(dds_entity_t participant, const char* topic,
                  const dds_topic_descriptor_t& reference, bool transient_local)
      : descriptor_(reference) {
    // "ros2_reference::tf2_msgs::msg::dds_::TFMessage_" → "tf2_msgs::msg::dds_::TFMessage_".
    name_ = std::string(reference.m_typename).substr(std::strlen("ros2_reference::"));
    descriptor_.m_typename = name_.c_str();
    topic_ = dds_create_topic(participant, &descriptor_, topic, nullptr, nullptr);
    dds_qos_t* qos = dds_create_qos();
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 100);  // what tf2 listeners ask for
    dds_qset_durability(qos,
                        transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    reader_ = dds_create_reader(participant, topic_, qos, nullptr);
    dds_delete_qos(qos);
  }
  ~ReferenceReader() {
    dds_delete(reader_);
    dds_delete(topic_);
  }
  bool ok() const { return topic_ > 0 && reader_ > 0; }
  // Calls `f` with each waiting sample (Cyclone's loan, valid during the call).
  template <class T, class F>
  int takeEach(F&& f) {
    int taken = 0;
    for (;;) {
      void* buffers[1] = {nullptr};
      dds_sample_info_t info;
      const dds_return_t n = dds_take(reader_, buffers, &info, 1, 1);
      if (n <= 0) return taken;
      if (info.valid_data) {
        f(*static_cast<const T*>(buffers[0]));
        ++taken;
      }
      dds_return_loan(reader_, buffers, n);
    }
  }

 private:
  dds_topic_descriptor_t descriptor_;
  std::string name_;
  dds_entity_t topic_ = 0, reader_ = 0;
};

using RefTf = ros2_reference_tf2_msgs_msg_dds__TFMessage_;
using RefString = ros2_reference_std_msgs_msg_dds__String_;
using RefPath = ros2_reference_nav_msgs_msg_dds__Path_;
using RefMarkers = ros2_reference_visualization_msgs_msg_dds__MarkerArray_;

struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};

double realtimeNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

class DaemonWithSimViewer : public quadmpc::test::DaemonSimSession {};

TEST_F(DaemonWithSimViewer, RvizTopicsAgreeWithTheSimulatorsGroundTruth) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  if (HasFatalFailure()) return;
  waitFor([] { return false; }, 2s);  // let the stand settle

  // /robot_description, joined late: transient local hands over the URDF published at start.
  ReferenceReader description(participant_->handle(), "rt/robot_description",
                              ros2_reference_std_msgs_msg_dds__String__desc, true);
  ASSERT_TRUE(description.ok());
  std::string urdf;
  for (int i = 0; i < 500 && urdf.empty(); ++i) {
    description.takeEach<RefString>([&](const RefString& s) { urdf = s.data; });
    std::this_thread::sleep_for(10ms);
  }
  std::ifstream file(quadmpc::test::source_path("config/robots/q12/robot.urdf"));
  std::stringstream expected;
  expected << file.rdbuf();
  EXPECT_EQ(urdf, expected.str()) << "the /robot_description sample is not the URDF";

  // /tf: the newest transform of each child frame.
  ReferenceReader tf(participant_->handle(), "rt/tf",
                     ros2_reference_tf2_msgs_msg_dds__TFMessage__desc, false);
  std::map<std::string, std::pair<std::string, Pose>> transforms;
  double stamp = 0.0;
  waitFor(
      [&] {
        tf.takeEach<RefTf>([&](const RefTf& m) {
          for (std::uint32_t i = 0; i < m.transforms._length; ++i) {
            const auto& t = m.transforms._buffer[i];
            Pose pose;
            pose.p = {t.transform.translation.x, t.transform.translation.y,
                      t.transform.translation.z};
            pose.q = Eigen::Quaterniond(t.transform.rotation.w, t.transform.rotation.x,
                                        t.transform.rotation.y, t.transform.rotation.z);
            transforms[t.child_frame_id] = {t.header.frame_id, pose};
            stamp = t.header.stamp.sec + 1e-9 * t.header.stamp.nanosec;
          }
        });
        return transforms.size() > 4;
      },
      10s);
  ASSERT_TRUE(transforms.count("trunk")) << "no odom → trunk transform";
  EXPECT_EQ(transforms["trunk"].first, "odom");
  EXPECT_NEAR(stamp, realtimeNow(), 2.0) << "tf stamps are not in system time";
  // Ground truth of the trunk now (standing still, so the newest of each agrees).
  const auto& o = truth_->pose.orientation;
  Pose truth;
  truth.p = {truth_->pose.position.x, truth_->pose.position.y, truth_->pose.position.z};
  truth.q = Eigen::Quaterniond(o.w, o.x, o.y, o.z);
  const Pose& estimated = transforms["trunk"].second;
  EXPECT_NEAR(estimated.p.z(), truth.p.z(), 0.02) << "the estimate's height against the truth";
  EXPECT_LT(estimated.q.angularDistance(truth.q), 0.05);
  // Every foot, placed through /tf on the true trunk pose, stands on the floor.
  for (const char* foot : {"FL_foot", "FR_foot", "RL_foot", "RR_foot"}) {
    ASSERT_TRUE(transforms.count(foot)) << foot;
    EXPECT_EQ(transforms[foot].first, "trunk") << foot;
    const Eigen::Vector3d world = truth.p + truth.q * transforms[foot].second.p;
    EXPECT_NEAR(world.z(), 0.0, 0.04) << foot << " is not on the floor";
  }

  // The plan: a path from the trunk over the horizon, and footholds on the floor.
  ReferenceReader path(participant_->handle(), "rt/quadmpc/plan/path",
                       ros2_reference_nav_msgs_msg_dds__Path__desc, false);
  ReferenceReader markers(participant_->handle(), "rt/quadmpc/plan/markers",
                          ros2_reference_visualization_msgs_msg_dds__MarkerArray__desc, false);
  std::vector<Eigen::Vector3d> poses, footholds;
  std::string frame;
  double dt = 0.0;
  int marker_count = 0;
  waitFor(
      [&] {
        path.takeEach<RefPath>([&](const RefPath& m) {
          frame = m.header.frame_id;
          poses.clear();
          for (std::uint32_t k = 0; k < m.poses._length; ++k) {
            const auto& p = m.poses._buffer[k].pose.position;
            poses.emplace_back(p.x, p.y, p.z);
          }
          if (m.poses._length > 1) {
            const auto& a = m.poses._buffer[0].header.stamp;
            const auto& b = m.poses._buffer[1].header.stamp;
            dt = (b.sec - a.sec) + 1e-9 * (static_cast<double>(b.nanosec) - a.nanosec);
          }
        });
        markers.takeEach<RefMarkers>([&](const RefMarkers& m) {
          marker_count = static_cast<int>(m.markers._length);
          for (std::uint32_t i = 0; i < m.markers._length; ++i) {
            const auto& marker = m.markers._buffer[i];
            if (std::string(marker.ns) != "footholds") continue;
            footholds.clear();
            for (std::uint32_t k = 0; k < marker.points._length; ++k)
              footholds.emplace_back(marker.points._buffer[k].x, marker.points._buffer[k].y,
                                     marker.points._buffer[k].z);
          }
        });
        return !poses.empty() && !footholds.empty();
      },
      10s);
  ASSERT_FALSE(poses.empty()) << "no plan path";
  EXPECT_EQ(frame, "odom");
  EXPECT_EQ(poses.size(), 51u) << "knots + 1 poses (config/q12.yaml: 50 knots)";
  EXPECT_NEAR(dt, 0.01, 1e-6);
  EXPECT_NEAR(poses.front().z(), truth.p.z(), 0.03) << "the plan starts away from the trunk";
  EXPECT_EQ(marker_count, 6) << "base path, four feet, footholds";
  ASSERT_EQ(footholds.size(), 4u) << "standing: the four stance feet";
  for (const auto& f : footholds) EXPECT_NEAR(f.z(), 0.0, 0.04) << "a foothold off the floor";

  // Rates over 3 s (config/q12.yaml: tf 50 Hz, plan 10 Hz by default).
  int tf_messages = 0, path_messages = 0, marker_messages = 0;
  waitFor(
      [&] {
        tf_messages += tf.takeEach<RefTf>([](const RefTf&) {});
        path_messages += path.takeEach<RefPath>([](const RefPath&) {});
        marker_messages += markers.takeEach<RefMarkers>([](const RefMarkers&) {});
        return false;
      },
      3s);
  std::printf("rates: /tf %.1f Hz, /quadmpc/plan/path %.1f Hz, /quadmpc/plan/markers %.1f Hz\n",
              tf_messages / 3.0, path_messages / 3.0, marker_messages / 3.0);
  EXPECT_GT(tf_messages, 3 * 25) << "/tf below half its 50 Hz";
  EXPECT_GT(path_messages, 3 * 5) << "the plan below half its 10 Hz";
  EXPECT_LT(path_messages, 3 * 15) << "the plan above its 10 Hz";
  std::printf(
      "/tf: %zu transforms, trunk z %.4f (truth %.4f); FL foot on the true trunk z %.4f; plan: "
      "%zu poses, first z %.4f, %zu footholds, first z %.4f\n",
      transforms.size(), estimated.p.z(), truth.p.z(),
      (truth.p + truth.q * transforms["FL_foot"].second.p).z(), poses.size(), poses.front().z(),
      footholds.size(), footholds.front().z());
}

}  // namespace
