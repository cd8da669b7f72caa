// The telemetry writers and the IMU input against real Cyclone DDS readers and writers (in
// this process: what is checked is the message content each one produces or understands).
#include <gtest/gtest.h>

#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/error.hpp>
#include <quadmpc/dds/imu_input.hpp>
#include <quadmpc/dds/telemetry_writers.hpp>
#include <quadmpc/dds/topic_names.hpp>

#include <limits>
#include <optional>
#include <thread>
#include <vector>

#include "support/child_process.hpp"

namespace quadmpc::dds {
namespace {

using namespace std::chrono_literals;

class Telemetry : public ::testing::Test {
 protected:
  // Takes one sample of T from `reader` within 5 s; false when none came.
  template <class T>
  static bool take_within(Reader<T>& reader, Sample<T>& sample) {
    for (int i = 0; i < 2500; ++i) {
      const auto took = reader.take(sample);
      if (took.ok() && took.value()) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }
  Participant participant_{static_cast<dds_domainid_t>(quadmpc::test::unique_domain_id())};
};

TEST_F(Telemetry, JointStatesCarryNamesAndValuesInOrder) {
  JointStateWriter writer(participant_, {"FL_hip", "FL_thigh", "FL_calf"});
  Topic<msg::JointState> topic(participant_, topics::kJointStates);
  Reader<msg::JointState> reader(participant_, topic, Qos::telemetry(8));
  const std::vector<double> q{0.1, 0.8, -1.5}, dq{0.0, 1.0, -1.0}, tau{0.5, 2.0, -3.25};
  Sample<msg::JointState> sample;
  bool got = false;
  for (int attempt = 0; attempt < 50 && !got; ++attempt) {
    ASSERT_TRUE(writer.publish(2'000'000'123, q, dq, tau).ok());
    got = take_within(reader, sample);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(sample->header.stamp.sec, 2);
  EXPECT_EQ(sample->header.stamp.nanosec, 123u);
  ASSERT_EQ(sample->name._length, 3u);
  EXPECT_STREQ(sample->name._buffer[1], "FL_thigh");
  EXPECT_EQ(std::vector<double>(view(sample->position).begin(), view(sample->position).end()), q);
  EXPECT_EQ(std::vector<double>(view(sample->velocity).begin(), view(sample->velocity).end()), dq);
  EXPECT_EQ(std::vector<double>(view(sample->effort).begin(), view(sample->effort).end()), tau);

  const std::vector<double> short_q{0.1, 0.2};
  const Status refused = writer.publish(0, short_q, dq, tau);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.failure().code, DDS_RETCODE_BAD_PARAMETER);
}

TEST_F(Telemetry, OdometryUsesRosQuaternionOrderAndFrames) {
  OdometryWriter writer(participant_, "odom", "base_link");
  Topic<msg::Odometry> topic(participant_, topics::kOdometry);
  Reader<msg::Odometry> reader(participant_, topic, Qos::telemetry(8));
  OdometryReport report;
  report.stamp_ns = 5;
  report.position = {1.0, 2.0, 0.3};
  report.orientation_wxyz = {0.5, 0.5, -0.5, 0.5};
  report.linear_velocity = {0.4, 0.0, 0.0};
  report.angular_velocity = {0.0, 0.0, 0.2};
  Sample<msg::Odometry> sample;
  bool got = false;
  for (int attempt = 0; attempt < 50 && !got; ++attempt) {
    ASSERT_TRUE(writer.publish(report).ok());
    got = take_within(reader, sample);
  }
  ASSERT_TRUE(got);
  EXPECT_STREQ(sample->header.frame_id, "odom");
  EXPECT_STREQ(sample->child_frame_id, "base_link");
  EXPECT_EQ(sample->pose.pose.position.z, 0.3);
  // geometry_msgs/Quaternion is x, y, z, w.
  EXPECT_EQ(sample->pose.pose.orientation.x, 0.5);
  EXPECT_EQ(sample->pose.pose.orientation.y, -0.5);
  EXPECT_EQ(sample->pose.pose.orientation.z, 0.5);
  EXPECT_EQ(sample->pose.pose.orientation.w, 0.5);
  EXPECT_EQ(sample->twist.twist.linear.x, 0.4);
  EXPECT_EQ(sample->twist.twist.angular.z, 0.2);
}

TEST_F(Telemetry, PlanListsFourFeetPerKnotKnotMajor) {
  PlanWriter writer(participant_, "odom");
  Topic<msg::Plan> topic(participant_, topics::kPlan);
  Reader<msg::Plan> reader(participant_, topic, Qos::telemetry(8));
  std::vector<PlanKnot> knots(2);
  for (std::size_t k = 0; k < 2; ++k) {
    knots[k].base_position = {0.1 * static_cast<double>(k), 0.0, 0.3};
    for (std::size_t f = 0; f < 4; ++f) knots[k].feet[f] = {static_cast<double>(10 * k + f), 0, 0};
    knots[k].contact_mask = static_cast<std::uint8_t>(k == 0 ? 0b1111 : 0b1001);
  }
  Sample<msg::Plan> sample;
  bool got = false;
  for (int attempt = 0; attempt < 50 && !got; ++attempt) {
    ASSERT_TRUE(writer.publish(1'000, 42, 0.025, knots).ok());
    got = take_within(reader, sample);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(sample->solve_seq, 42u);
  EXPECT_EQ(sample->dt, 0.025);
  ASSERT_EQ(sample->base_poses._length, 2u);
  EXPECT_EQ(sample->base_poses._buffer[1].position.x, 0.1);
  EXPECT_EQ(sample->base_poses._buffer[1].orientation.w, 1.0);
  ASSERT_EQ(sample->foot_positions._length, 8u);
  for (std::uint32_t i = 0; i < 8; ++i) {
    // Knot k, foot f sits at index 4k + f and was given x = 10k + f.
    EXPECT_EQ(sample->foot_positions._buffer[i].x, static_cast<double>(10 * (i / 4) + i % 4));
  }
  ASSERT_EQ(sample->contact_masks._length, 2u);
  EXPECT_EQ(sample->contact_masks._buffer[1], 0b1001);
}

TEST_F(Telemetry, ImuInputReturnsTheNewestSample) {
  ImuInput input(participant_);
  Topic<msg::Imu> topic(participant_, topics::kImu);
  Writer<msg::Imu> writer(participant_, topic, Qos::telemetry());
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  EXPECT_FALSE(input.poll().has_value());
  msg::Imu imu{};
  imu.header.frame_id = borrow("imu");
  for (int i = 1; i <= 3; ++i) {
    imu.header.stamp = {i, 0};
    imu.angular_velocity.z = 0.1 * i;
    ASSERT_TRUE(writer.write(imu).ok());
  }
  std::optional<ImuSample> newest;
  for (int i = 0; i < 500 && !(newest && newest->stamp_ns == 3'000'000'000); ++i) {
    if (auto got = input.poll()) newest = got;
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(newest);
  EXPECT_EQ(newest->stamp_ns, 3'000'000'000);
  EXPECT_DOUBLE_EQ(newest->angular_velocity[2], 0.3);
  EXPECT_FALSE(input.poll().has_value());  // nothing new since
}

// One NaN in a reading would stay in the estimator's Kalman state for good: such samples, and
// huge ones that overflow in its rotations, are dropped and counted.
TEST(ImuReading, NonFiniteAndHugeReadingsAreUnusable) {
  msg::Imu imu{};
  imu.orientation = {0.0, 0.0, 0.0, 1.0};
  imu.linear_acceleration.z = 9.81;
  EXPECT_TRUE(usable_imu_sample(imu).has_value());
  auto broken = [&](auto&& edit) {
    msg::Imu b = imu;
    edit(b);
    return !usable_imu_sample(b).has_value();
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(broken([&](msg::Imu& b) { b.angular_velocity.y = nan; }));
  EXPECT_TRUE(broken([&](msg::Imu& b) { b.linear_acceleration.x = -inf; }));
  EXPECT_TRUE(broken([&](msg::Imu& b) { b.orientation.w = nan; }));
  EXPECT_TRUE(broken([&](msg::Imu& b) { b.linear_acceleration.z = 1e308; }));
  EXPECT_TRUE(broken([&](msg::Imu& b) { b.angular_velocity.z = kMaxImuRate * 1.01; }));
  EXPECT_FALSE(broken([&](msg::Imu& b) { b.orientation_covariance[0] = nan; }));  // unused
}

TEST_F(Telemetry, ImuInputDropsUnusableSamples) {
  ImuInput input(participant_);
  Topic<msg::Imu> topic(participant_, topics::kImu);
  Writer<msg::Imu> writer(participant_, topic, Qos::telemetry());
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  msg::Imu imu{};
  imu.header.frame_id = borrow("imu");
  imu.orientation.w = 1.0;
  imu.header.stamp = {1, 0};
  ASSERT_TRUE(writer.write(imu).ok());
  msg::Imu bad = imu;
  bad.header.stamp = {2, 0};
  bad.linear_acceleration.x = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(writer.write(bad).ok());
  std::optional<ImuSample> newest;
  for (int i = 0; i < 500 && input.dropped() == 0; ++i) {
    if (auto got = input.poll()) newest = got;
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(input.dropped(), 1u);
  ASSERT_TRUE(newest);  // the good sample, not the NaN one that came after it
  EXPECT_EQ(newest->stamp_ns, 1'000'000'000);
}

TEST_F(Telemetry, SetupErrorsAreExceptionsNamingTheTopic) {
  Topic<msg::Twist> topic(participant_, "rt/setup_error");
  Qos no_history;
  no_history.keep_last(0);  // a history depth of 0 is invalid
  try {
    Reader<msg::Twist> reader(participant_, topic, no_history);
    FAIL() << "no exception";
  } catch (const DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("create reader for rt/setup_error"), std::string::npos)
        << e.what();
    EXPECT_LT(e.code(), 0);
  }
  EXPECT_THROW(Writer<msg::Twist>(participant_, topic, no_history), DdsError);
}

TEST_F(Telemetry, GuardConditionWakesAWaitSetAndDataDoesToo) {
  WaitSet waitset(participant_);
  GuardCondition guard(participant_);
  waitset.attach(guard, 7);
  EXPECT_EQ(waitset.wait(10ms), 0);  // nothing attached has triggered
  guard.trigger();
  EXPECT_EQ(waitset.wait(5s), 1);
  guard.reset();
  EXPECT_EQ(waitset.wait(10ms), 0);

  ImuInput input(participant_);
  input.attach(waitset, 8);
  Topic<msg::Imu> topic(participant_, topics::kImu);
  Writer<msg::Imu> writer(participant_, topic, Qos::telemetry());
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  msg::Imu imu{};
  imu.header.frame_id = borrow("imu");
  ASSERT_TRUE(writer.write(imu).ok());
  EXPECT_EQ(waitset.wait(5s), 1);
  EXPECT_TRUE(input.poll().has_value());
}

}  // namespace
}  // namespace quadmpc::dds
