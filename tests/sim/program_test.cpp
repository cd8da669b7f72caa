// quadmpc-sim as a separate process: its IMU and ground-truth topics heard over real Cyclone
// DDS, its files, a controller standing the robot up over the udp:// buses in real time, and
// a clean stop on SIGTERM.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "quadmpc/dds/command_input.hpp"
#include "quadmpc/dds/conversions.hpp"
#include "quadmpc/dds/participant.hpp"
#include "quadmpc/dds/reader.hpp"
#include "quadmpc/dds/topic_names.hpp"
#include "quadmpc/sim/ground_truth_csv.hpp"
#include "quadmpc/sim/sim_dds.hpp"
#include "sim_process.hpp"
#include "sim_test_support.hpp"

namespace quadmpc::sim {
namespace {

using namespace std::chrono_literals;

std::int64_t stamp_ns(const dds::msg::Time& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}

class SimProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    // 201..230: apart from the 1..200 the DDS tests use, so a parallel run of theirs never
    // publishes on our rt/imu.
    domain_ = 201 + static_cast<int>(::getpid() % 30);
    ::setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    out_ = std::filesystem::temp_directory_path() /
           ("quadmpc-sim-program-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(out_);
    config_ = test::q12_on_udp();
  }
  void TearDown() override { std::filesystem::remove_all(out_); }

  std::vector<std::string> command(std::vector<std::string> extra) const {
    std::vector<std::string> argv{QUADMPC_SIM_PROGRAM, "--config",
                                  quadmpc::test::source_path("config/q12.yaml"), "--out",
                                  out_.string()};
    for (const auto& bus : config_.motors.buses) {
      argv.push_back("--bus");
      argv.push_back(bus.name + "=" + bus.spec);
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
  }

  std::vector<std::vector<double>> csv_rows() const {
    std::ifstream in(out_ / "ground_truth.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.substr(0, line.find(",FL_foot_fx")), kGroundTruthCsvHeader);
    EXPECT_NE(line.find(",RR_foot_fz,q_FL_hip_joint,q_FL_thigh_joint,"), std::string::npos) << line;
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
      std::vector<double> row;
      std::size_t start = 0;
      while (start <= line.size()) {
        const auto comma = line.find(',', start);
        row.push_back(std::stod(line.substr(start, comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      EXPECT_EQ(row.size(), 14u + 3 * 4 + 12) << line;  // 4 feet's forces, 12 joint angles
      rows.push_back(row);
    }
    return rows;
  }

  int domain_ = 0;
  std::filesystem::path out_;
  SimConfig config_;
};

TEST_F(SimProgram, ImuTopicAgreesWithGroundTruthWithinItsNoise) {
  const dds::Participant participant(static_cast<dds_domainid_t>(domain_));
  dds::Topic<dds::msg::Imu> imu_topic(participant, dds::topics::kImu);
  dds::Reader<dds::msg::Imu> imu_reader(participant, imu_topic, dds::Qos::telemetry(4000));
  dds::Topic<dds::msg::GroundTruth> truth_topic(participant, kGroundTruthTopic);
  dds::Reader<dds::msg::GroundTruth> truth_reader(participant, truth_topic,
                                                  dds::Qos::telemetry(4000));

  test::SimProcess sim(command({"--duration", "3"}));
  struct Truth {
    Eigen::Quaterniond q;
    Eigen::Vector3d v, w;
    double foot_fz = 0.0;  // sum over the feet
  };
  std::map<std::int64_t, Truth> truths;
  std::vector<std::pair<std::int64_t, dds::ImuSample>> imus;
  dds::Sample<dds::msg::Imu> imu;
  dds::Sample<dds::msg::GroundTruth> truth;
  std::size_t malformed = 0;
  auto drain = [&] {
    while (imu_reader.take(imu).value())
      imus.emplace_back(stamp_ns(imu->header.stamp), dds::to_imu_sample(*imu));
    while (truth_reader.take(truth).value()) {
      const auto& p = truth->pose.orientation;
      const auto& l = truth->linear_velocity;
      const auto& a = truth->angular_velocity;
      const auto names = dds::view(truth->foot_names);
      const auto forces = dds::view(truth->foot_forces);
      if (names.size() != 4 || forces.size() != 4 || std::string(names[2]) != "RL_foot" ||
          std::string(truth->child_frame_id) != "trunk") {
        ++malformed;
      }
      double fz = 0.0;
      for (const auto& f : forces) fz += f.z;
      truths[stamp_ns(truth->header.stamp)] = {Eigen::Quaterniond(p.w, p.x, p.y, p.z),
                                               Eigen::Vector3d(l.x, l.y, l.z),
                                               Eigen::Vector3d(a.x, a.y, a.z), fz};
    }
  };
  const auto give_up = std::chrono::steady_clock::now() + 40s;
  while (sim.running() && std::chrono::steady_clock::now() < give_up) {
    drain();
    std::this_thread::sleep_for(2ms);
  }
  drain();
  ASSERT_EQ(sim.wait(5s), 0);

  const ImuSettings& noise = config_.simulator.imu;
  const Eigen::Vector3d gyro_bias(noise.gyro_bias.data()), accel_bias(noise.accel_bias.data());
  std::size_t pairs = 0, at_rest = 0;
  Eigen::Vector3d gyro_error_sum = Eigen::Vector3d::Zero();
  const std::int64_t t0 = truths.empty() ? 0 : truths.begin()->first;
  for (const auto& [stamp, m] : imus) {
    const auto it = truths.find(stamp);
    if (it == truths.end()) continue;
    ++pairs;
    const Truth& t = it->second;
    const Eigen::Quaterniond q(m.orientation_wxyz[0], m.orientation_wxyz[1], m.orientation_wxyz[2],
                               m.orientation_wxyz[3]);
    // 6 sigma of each noise (the orientation noise's angle is 3-dimensional: sqrt(3) sigma rms).
    EXPECT_LT(q.angularDistance(t.q), 6 * std::sqrt(3.0) * noise.orientation_noise);
    const Eigen::Vector3d w(m.angular_velocity.data());
    const Eigen::Vector3d gyro_error = w - t.w - gyro_bias;
    gyro_error_sum += w - t.w;
    EXPECT_LT(gyro_error.cwiseAbs().maxCoeff(), 6 * noise.gyro_noise);
    // Once the robot lies still, the accelerometer reads the gravity reaction.
    if (static_cast<double>(stamp - t0) * 1e-9 > 2.0 && t.v.norm() < 1e-3 && t.w.norm() < 1e-2) {
      ++at_rest;
      const Eigen::Vector3d a(m.linear_acceleration.data());
      const Eigen::Vector3d expected = t.q.conjugate() * Eigen::Vector3d(0, 0, 9.81) + accel_bias;
      EXPECT_LT((a - expected).cwiseAbs().maxCoeff(), 6 * noise.accel_noise + 0.01);
    }
  }
  EXPECT_EQ(malformed, 0u);
  // Lying on its trunk, the legs rest their feet on the ground: some weight, never all of it.
  if (!truths.empty()) {
    const double fz = truths.rbegin()->second.foot_fz;
    EXPECT_GT(fz, 0.0);
    EXPECT_LT(fz, test::kTotalMass * test::kGravity);
  }
  // The IMU runs at 1 kHz and the ground truth at 500 Hz over 3 s; best effort may lose some.
  EXPECT_GT(pairs, 500u);
  EXPECT_GT(at_rest, 100u);
  if (pairs > 0) {
    const Eigen::Vector3d mean = gyro_error_sum / static_cast<double>(pairs);
    EXPECT_LT((mean - gyro_bias).cwiseAbs().maxCoeff(),
              5 * noise.gyro_noise / std::sqrt(static_cast<double>(pairs)) + 1e-4);
  }

  // The files: the CSV at the ground-truth rate (>= 100 Hz) and a candump log per bus.
  const auto rows = csv_rows();
  ASSERT_GT(rows.size(), 300u);
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_LE(rows[i][0] - rows[i - 1][0], 0.01 + 1e-9);
  EXPECT_NEAR(rows.back()[3], test::kTrunkHalfHeight, 0.003);
  for (const auto& bus : config_.motors.buses) {
    EXPECT_TRUE(std::filesystem::exists(out_ / (bus.name + ".log"))) << bus.name;
  }
}

TEST_F(SimProgram, ControllerStandsTheRobotInRealTime) {
  const dds::Participant participant(static_cast<dds_domainid_t>(domain_));
  dds::Topic<dds::msg::Imu> imu_topic(participant, dds::topics::kImu);
  dds::Reader<dds::msg::Imu> imu_reader(participant, imu_topic, dds::Qos::telemetry());
  test::SimProcess sim(command({"--duration", "6"}));
  // Ready once its IMU is heard (its buses are open by then).
  dds::Sample<dds::msg::Imu> imu;
  bool heard = false;
  for (int i = 0; i < 5000 && !heard && sim.running(); ++i) {
    heard = imu_reader.take(imu).value();
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(heard);

  // A 1 kHz PD controller (wall clock), as the daemon would run it.
  test::Controller controller(config_);
  const auto& pose = config_.robot.standing_pose.joints;
  auto next = std::chrono::steady_clock::now();
  const auto end = next + 4s;
  while (std::chrono::steady_clock::now() < end && sim.running()) {
    // Enable whatever does not report enabled yet (a frame may go out before the simulator's
    // bus endpoint is registered), as a daemon's start-up would.
    bool all_enabled = true;
    for (const auto& [joint, q] : pose) {
      all_enabled =
          all_enabled && controller.feedback(joint).joint.status == can::MotorStatus::kEnabled;
    }
    if (!all_enabled) controller.send_special(can::SpecialCommand::kEnable);
    controller.send_pd(pose, 200.0, 3.0);
    controller.poll();
    next += 1ms;
    std::this_thread::sleep_until(next);
  }
  for (const auto& [joint, q] : pose) {
    const auto& fb = controller.feedback(joint);
    EXPECT_EQ(fb.joint.status, can::MotorStatus::kEnabled) << joint;
    EXPECT_NEAR(fb.joint.position, q, 0.05) << joint;
    EXPECT_GT(fb.count, 1000u) << joint;
  }
  sim.signal(SIGTERM);
  ASSERT_EQ(sim.wait(10s), 0);
  // Standing at the height the geometry gives, checked in the CSV written by the process.
  const auto rows = csv_rows();
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back()[3], test::kStandingHeight, 0.015);
}

TEST_F(SimProgram, ScenarioSendsCommandsOverDdsAndPushesTheTrunk) {
  const dds::Participant participant(static_cast<dds_domainid_t>(domain_));
  dds::Topic<dds::msg::GaitCommand> gait_topic(participant, dds::topics::kGaitCommand);
  dds::Reader<dds::msg::GaitCommand> gait_reader(participant, gait_topic,
                                                 dds::Qos::command().keep_last(100));
  dds::Topic<dds::msg::Twist> twist_topic(participant, dds::topics::kCmdVel);
  dds::Reader<dds::msg::Twist> twist_reader(participant, twist_topic,
                                            dds::Qos::command().keep_last(100));
  dds::Topic<dds::msg::EStop> estop_topic(participant, dds::topics::kEStop);
  dds::Reader<dds::msg::EStop> estop_reader(participant, estop_topic, dds::Qos::command());
  const auto scenario = out_.string() + "-scenario.yaml";
  std::ofstream(scenario) << R"(
duration: 2.6
events:
  - at: 0.2
    gait_command: {mode: locomote, gait: trot, vx: 0.3, yaw_rate: -0.1, repeat_hz: 10, until: 2.0}
  - at: 0.3
    cmd_vel: {vx: 0.25, vy: 0.05, repeat_hz: 10, until: 2.0}
  - at: 2.0
    estop: {reason: scenario says stop}
  - at: 2.2
    push: {force: [0, 0, 400], duration: 0.1}
)";
  test::SimProcess sim(command({"--scenario", scenario}));
  dds::Sample<dds::msg::GaitCommand> gait;
  dds::Sample<dds::msg::Twist> twist;
  dds::Sample<dds::msg::EStop> estop;
  int gaits = 0, twists = 0, estops = 0;
  const auto give_up = std::chrono::steady_clock::now() + 40s;
  auto drain = [&] {
    while (gait_reader.take(gait).value()) {
      ++gaits;
      EXPECT_EQ(gait->mode, 4);  // MODE_LOCOMOTE
      EXPECT_EQ(gait->gait, 1);  // GAIT_TROT
      EXPECT_EQ(gait->velocity.linear.x, 0.3);
      EXPECT_EQ(gait->velocity.angular.z, -0.1);
    }
    while (twist_reader.take(twist).value()) {
      ++twists;
      EXPECT_EQ(twist->linear.x, 0.25);
      EXPECT_EQ(twist->linear.y, 0.05);
    }
    while (estop_reader.take(estop).value()) {
      ++estops;
      EXPECT_TRUE(estop->engage);
      EXPECT_STREQ(estop->reason, "scenario says stop");
    }
  };
  while (sim.running() && std::chrono::steady_clock::now() < give_up) {
    drain();
    std::this_thread::sleep_for(5ms);
  }
  drain();
  ASSERT_EQ(sim.wait(5s), 0);
  std::filesystem::remove(scenario);
  // Discovery may swallow the first few; the repeats (10 Hz for 1.8 s) must get through.
  EXPECT_GE(gaits, 5);
  EXPECT_GE(twists, 5);
  EXPECT_EQ(estops, 1);
  // The robot lay still on its trunk until the upward push at 2.2 s lifted it.
  const auto rows = csv_rows();
  ASSERT_FALSE(rows.empty());
  EXPECT_NEAR(rows.back()[0], 2.6, 0.01);
  double before = 0.0, highest_after = 0.0;
  for (const auto& row : rows) {
    if (row[0] > 2.0 && row[0] < 2.2) before = std::max(before, row[3]);
    if (row[0] > 2.2) highest_after = std::max(highest_after, row[3]);
  }
  EXPECT_NEAR(before, test::kTrunkHalfHeight, 0.003);
  EXPECT_GT(highest_after, before + 0.01);
}

// A stall of the whole machine (here SIGSTOP; on this VM its host pausing the vCPUs) stops the
// controller too. By default the simulated world pauses with it: the IMU's stamps, simulated
// time on the sim's clock, fall behind the wall clock by the stall. Told to catch up, the
// simulator fast-forwards instead and the stamps come back to the wall clock.
TEST_F(SimProgram, AMachineStallPausesTheWorldUnlessToldToCatchUp) {
  const dds::Participant participant(static_cast<dds_domainid_t>(domain_));
  dds::Topic<dds::msg::Imu> imu_topic(participant, dds::topics::kImu);
  for (const bool catch_up : {false, true}) {
    SCOPED_TRACE(catch_up ? "--max-catch-up 10" : "default");
    dds::Reader<dds::msg::Imu> reader(participant, imu_topic, dds::Qos::telemetry(4000));
    std::vector<std::string> extra{"--duration", "2.5"};
    if (catch_up) extra.insert(extra.end(), {"--max-catch-up", "10"});
    test::SimProcess sim(command(extra));
    std::vector<std::pair<std::int64_t, std::int64_t>> lag;  // (arrival, arrival - stamp)
    dds::Sample<dds::msg::Imu> imu;
    auto drain = [&] {
      while (reader.take(imu).value()) {
        const std::int64_t now = dds::monotonic_now_ns();
        lag.emplace_back(now, now - stamp_ns(imu->header.stamp));
      }
    };
    const auto give_up = std::chrono::steady_clock::now() + 30s;
    while (lag.empty() && std::chrono::steady_clock::now() < give_up) {
      drain();
      std::this_thread::sleep_for(2ms);
    }
    ASSERT_FALSE(lag.empty()) << "no IMU sample";
    const auto drain_for = [&](std::chrono::milliseconds d) {
      const auto until = std::chrono::steady_clock::now() + d;
      while (std::chrono::steady_clock::now() < until) {
        drain();
        std::this_thread::sleep_for(2ms);
      }
    };
    drain_for(800ms);
    const std::int64_t stopped = dds::monotonic_now_ns();
    sim.signal(SIGSTOP);
    std::this_thread::sleep_for(400ms);
    sim.signal(SIGCONT);
    const std::int64_t resumed = dds::monotonic_now_ns();
    while (sim.running() && std::chrono::steady_clock::now() < give_up) drain_for(10ms);
    drain();
    ASSERT_EQ(sim.wait(5s), 0);
    // Medians over windows clear of the stall, so the host's own short pauses do not count.
    const auto median_lag_s = [&](std::int64_t from, std::int64_t to) {
      std::vector<std::int64_t> in;
      for (const auto& [at, l] : lag)
        if (at >= from && at < to) in.push_back(l);
      if (in.empty()) return std::nan("");
      std::nth_element(in.begin(), in.begin() + in.size() / 2, in.end());
      return static_cast<double>(in[in.size() / 2]) * 1e-9;
    };
    const double before = median_lag_s(stopped - 500'000'000, stopped - 50'000'000);
    const double after = median_lag_s(resumed + 300'000'000, resumed + 800'000'000);
    ASSERT_TRUE(std::isfinite(before) && std::isfinite(after)) << lag.size() << " samples";
    // DIR/sim_clock.csv: the wall clock of simulated time, a row at the start and per pause.
    std::ifstream clock_csv(out_ / "sim_clock.csv");
    std::string line;
    std::getline(clock_csv, line);
    EXPECT_EQ(line, "t,monotonic_s");
    std::vector<std::pair<double, double>> rows;  // (monotonic s, its offset from sim time)
    double t = 0.0, monotonic = 0.0;
    char comma = 0;
    while (clock_csv >> t >> comma >> monotonic) rows.emplace_back(monotonic, monotonic - t);
    ASSERT_FALSE(rows.empty());
    double paused_in_stall = 0.0;  // what the rows say the world paused around our stall
    for (std::size_t i = 1; i < rows.size(); ++i) {
      if (rows[i].first * 1e9 >= static_cast<double>(stopped) &&
          rows[i].first * 1e9 < static_cast<double>(resumed) + 0.3e9)
        paused_in_stall += rows[i].second - rows[i - 1].second;
    }
    if (catch_up) {
      EXPECT_LT(std::abs(after - before), 0.1) << before << " s before, " << after << " s after";
      EXPECT_EQ(rows.size(), 1u);
    } else {
      EXPECT_GT(after - before, 0.3) << before << " s before, " << after << " s after";
      EXPECT_GT(paused_in_stall, 0.35);
      EXPECT_LT(paused_in_stall, 0.4 + 0.3);
    }
  }
}

TEST_F(SimProgram, StopsCleanlyOnSigint) {
  test::SimProcess sim(command({}));
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(sim.running());
  sim.signal(SIGINT);
  ASSERT_EQ(sim.wait(10s), 0);
  const auto rows = csv_rows();  // every row complete
  EXPECT_GT(rows.size(), 50u);
  EXPECT_NEAR(rows.front()[14 + 12 + 1], 0.9, 1e-6);  // q_FL_thigh_joint at the standing pose
}

TEST_F(SimProgram, BadConfigIsAClearErrorWithExitStatusOne) {
  const std::filesystem::path bad = std::filesystem::temp_directory_path() /
                                    ("quadmpc-sim-bad-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(bad) << "buses: []\nmotors: []\n";
  test::SimProcess sim({QUADMPC_SIM_PROGRAM, "--config", bad.string()});
  EXPECT_EQ(sim.wait(10s), 1);
  test::SimProcess usage({QUADMPC_SIM_PROGRAM, "--fast"});
  EXPECT_EQ(usage.wait(10s), 2);
  std::filesystem::remove(bad);
}

}  // namespace
}  // namespace quadmpc::sim
