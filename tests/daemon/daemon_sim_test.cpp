// quadmpcd and quadmpc-sim as separate processes: CAN over udp:// buses (ports unique to this
// test process), IMU, commands and status over real Cyclone DDS (a domain of 231..250 locked per
// test process, beside the ranges tests/dds and tests/sim use). Commands come from quadmpc-ctl, the
// operator's tool.
//
// Timing is never asserted tightly: this runs on a loaded 2-core VM where the simulator itself
// falls behind by tens of milliseconds and the whole VM stalls for up to a few hundred now and
// then, so the daemon runs with a 0.2 s motor timeout and 1 s policy and IMU age limits (--set),
// the simulated motors with a 0.3 s CAN timeout (config()), and every wait has a generous
// deadline. The 5 ms motor-timeout reaction is checked on simulated
// time by tests/lockstep. The tests run one at a time (RUN_SERIAL): two closed loops at once
// would share two cores.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "child_process.hpp"
#include "dds_test_domain.hpp"
#include "quadmpc/dds/conversions.hpp"
#include "quadmpc/dds/messages.hpp"
#include "quadmpc/dds/participant.hpp"
#include "quadmpc/dds/qos.hpp"
#include "quadmpc/dds/reader.hpp"
#include "quadmpc/dds/sample.hpp"
#include "quadmpc/dds/topic.hpp"
#include "quadmpc/dds/topic_names.hpp"
#include "test_paths.hpp"

namespace {

using namespace std::chrono_literals;
namespace dds = quadmpc::dds;
using quadmpc::test::Child;

// One ground-truth sample, in the heading frame.
struct TruthSample {
  double t = 0, z = 0, v_forward = 0, v_lateral = 0, yaw_rate = 0, tilt = 0;
};

class DaemonWithSim : public ::testing::Test {
 protected:
  void SetUp() override {
    static int instance = 0;
    domain_ = quadmpc::test::lockFreeDomain();
    ::setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    // Four ports per test, from a range chosen by the process id, distinct per test in it.
    const int base = 46000 + static_cast<int>(::getpid() % 500) * 16 + 4 * (instance++ % 4);
    for (int b = 0; b < 4; ++b) {
      static const char* names[] = {"FL", "FR", "RL", "RR"};
      buses_.push_back("--bus");
      buses_.push_back(std::string(names[b]) + "=udp://127.0.0.1:" + std::to_string(base + b));
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("quadmpcd-sim-test-" + std::to_string(::getpid()) + "-" + std::to_string(instance));
    std::filesystem::create_directories(dir_);
    participant_ = std::make_unique<dds::Participant>(static_cast<dds_domainid_t>(domain_));
    status_topic_ =
        std::make_unique<dds::Topic<dds::msg::Status>>(*participant_, dds::topics::kStatus);
    status_reader_ = std::make_unique<dds::Reader<dds::msg::Status>>(*participant_, *status_topic_,
                                                                     dds::Qos::telemetry(64));
    truth_topic_ = std::make_unique<dds::Topic<dds::msg::GroundTruth>>(
        *participant_, "rt/quadmpc/sim/ground_truth");
    truth_reader_ = std::make_unique<dds::Reader<dds::msg::GroundTruth>>(
        *participant_, *truth_topic_, dds::Qos::telemetry(64));
  }

  std::unique_ptr<Child> startSim(const std::string& scenario = "") {
    // Real-time priority below the daemon's threads: the simulated robot keeps time even when
    // the machine is busy (where permitted; otherwise it says so and runs normally).
    std::vector<std::string> argv = {QUADMPC_SIM_PROGRAM, "--config", config(), "--duration", "60",
                                     "--priority",        "50"};
    if (!scenario.empty()) {
      const auto path = (dir_ / "scenario.yaml").string();
      std::ofstream(path) << scenario;
      argv.push_back("--scenario");
      argv.push_back(path);
    }
    argv.insert(argv.end(), buses_.begin(), buses_.end());
    return std::make_unique<Child>(argv, (dir_ / "sim.log").string());
  }
  std::unique_ptr<Child> startDaemon() {
    std::vector<std::string> argv = {QUADMPCD_PROGRAM,
                                     "--config",
                                     config(),
                                     "--set",
                                     "safety.motor_timeout_s=0.2",
                                     "--set",
                                     "safety.max_policy_age_s=1.0",
                                     "--set",
                                     "imu.timeout_s=1.0",
                                     "--record",
                                     (dir_ / "telemetry").string()};
    argv.insert(argv.end(), buses_.begin(), buses_.end());
    return std::make_unique<Child>(argv, (dir_ / "daemon.log").string());
  }
  int ctl(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {QUADMPC_CTL_PROGRAM};
    argv.insert(argv.end(), args.begin(), args.end());
    Child c(argv, (dir_ / "ctl.log").string());
    return c.wait(20s);
  }
  // The shipped config, but with the simulated motors' own CAN timeout at 0.3 s instead of the
  // drivers' 0.1 s: this VM's host stops the daemon's vCPU for up to ~130 ms now and then, and
  // a real driver would then disable itself, which is not what these tests are about (the
  // daemon's hold gains carry the robot through the blackout; tests/lockstep shows that on
  // simulated time). Written once per test next to its logs; the URDF path made absolute.
  std::string config() {
    if (!config_.empty()) return config_;
    std::ifstream in(quadmpc::test::source_path("config/q12.yaml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const auto replace = [&s](const std::string& from, const std::string& to) {
      const auto at = s.find(from);
      if (at == std::string::npos) throw std::runtime_error("config/q12.yaml has no " + from);
      s.replace(at, from.size(), to);
    };
    replace("urdf: robots/q12/robot.urdf",
            "urdf: " + quadmpc::test::source_path("config/robots/q12/robot.urdf"));
    replace("can_timeout_s: 0.1 ", "can_timeout_s: 0.3 ");
    config_ = (dir_ / "q12.yaml").string();
    std::ofstream(config_) << s;
    return config_;
  }

  // Polls the status and ground truth topics until `done` holds or `timeout` passes.
  bool waitFor(const std::function<bool()>& done, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      while (status_reader_->take(status_).value()) {
        have_status_ = true;
        mode_ = status_->mode;
        solver_rate_ = status_->solver_rate;
        fault_mask_ = status_->fault_mask;
        const auto buses = dds::view(status_->buses);
        bus_rx_ = buses.empty() ? 0 : buses[0].rx_frames;
        for (const auto& b : buses) bus_rx_ = std::min<std::uint64_t>(bus_rx_, b.rx_frames);
        reasons_.clear();
        for (const auto* r : dds::view(status_->fault_reasons)) reasons_ += std::string(r) + " ";
      }
      while (truth_reader_->take(truth_).value()) {
        have_truth_ = true;
        height_ = truth_->pose.position.z;
        TruthSample t;
        // The stamp is the simulator's start (CLOCK_MONOTONIC) plus simulated time; the first
        // sample seen stands for the start (the reader exists before the simulator does).
        const double stamp = truth_->header.stamp.sec + 1e-9 * truth_->header.stamp.nanosec;
        if (first_stamp_ < 0.0) first_stamp_ = stamp;
        t.t = stamp - first_stamp_;
        t.z = height_;
        const auto& o = truth_->pose.orientation;
        const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
        const double yaw = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                                      1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
        const Eigen::Vector3d v(truth_->linear_velocity.x, truth_->linear_velocity.y,
                                truth_->linear_velocity.z);
        const Eigen::Vector3d w(truth_->angular_velocity.x, truth_->angular_velocity.y,
                                truth_->angular_velocity.z);
        t.v_forward = std::cos(yaw) * v.x() + std::sin(yaw) * v.y();
        t.v_lateral = -std::sin(yaw) * v.x() + std::cos(yaw) * v.y();
        t.yaw_rate = (q * w).z();
        t.tilt = std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
        if (recording_) samples_.push_back(t);
        sim_time_ = t.t;
      }
      if (done()) return true;
      std::this_thread::sleep_for(5ms);
    }
    return false;
  }
  // Records ground truth for `duration`, failing early if the robot leaves `mode`.
  std::vector<TruthSample> record(std::chrono::seconds duration, std::uint8_t mode) {
    samples_.clear();
    recording_ = true;
    left_mode_ = false;
    waitFor(
        [&] {
          if (mode_ != mode) left_mode_ = true;
          return left_mode_;
        },
        duration);
    recording_ = false;
    return samples_;
  }
  struct Means {
    double v_forward = 0, v_lateral = 0, yaw_rate = 0, z_min = 1e9, z_max = -1e9, tilt_max = 0;
  };
  static Means means(const std::vector<TruthSample>& s) {
    Means m;
    for (const auto& x : s) {
      m.v_forward += x.v_forward / s.size();
      m.v_lateral += x.v_lateral / s.size();
      m.yaw_rate += x.yaw_rate / s.size();
      m.z_min = std::min(m.z_min, x.z);
      m.z_max = std::max(m.z_max, x.z);
      m.tilt_max = std::max(m.tilt_max, x.tilt);
    }
    return m;
  }
  std::unique_ptr<Child> walk(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {QUADMPC_CTL_PROGRAM, "walk"};
    argv.insert(argv.end(), args.begin(), args.end());
    return std::make_unique<Child>(argv, (dir_ / "walk.log").string());
  }
  // stand, then wait for the MPC to hold the robot (STAND). The stand request waits for the
  // motors' first replies: sent before them, it is refused ("has not answered yet"), as it
  // would be on the robot.
  void standUnderMpc(Child& sim, Child& daemon) {
    ASSERT_TRUE(waitFor([&] { return have_status_ && have_truth_ && bus_rx_ > 100; }, 30s))
        << logs(sim, daemon);
    ASSERT_EQ(ctl({"stand"}), 0);
    ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 30s)) << logs(sim, daemon);
  }

  std::string logs(Child& sim, Child& daemon) const {
    return "--- daemon:\n" + daemon.output() + "--- sim:\n" + sim.output();
  }

  // Standing height of the shipped standing pose (config/q12.yaml robot.standing_pose).
  static constexpr double kStandingHeight = 0.2848;
  static constexpr std::uint8_t kModePassive = 0, kModeDamping = 1, kModeStandUp = 2,
                                kModeStand = 3, kModeLocomote = 4, kModeFault = 6;
  // The commanded body height (config/q12.yaml gaits.body_height).
  static constexpr double kBodyHeight = 0.285;

  int domain_ = 0;
  std::vector<std::string> buses_;
  std::filesystem::path dir_;
  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Topic<dds::msg::Status>> status_topic_;
  std::unique_ptr<dds::Reader<dds::msg::Status>> status_reader_;
  std::unique_ptr<dds::Topic<dds::msg::GroundTruth>> truth_topic_;
  std::unique_ptr<dds::Reader<dds::msg::GroundTruth>> truth_reader_;
  dds::Sample<dds::msg::Status> status_;
  dds::Sample<dds::msg::GroundTruth> truth_;
  bool have_status_ = false, have_truth_ = false;
  std::string config_;
  std::uint8_t mode_ = 255;
  std::uint32_t fault_mask_ = 0;
  std::string reasons_;
  std::uint64_t bus_rx_ = 0;  // frames received on the quietest bus, from the status
  double height_ = NAN;
  double solver_rate_ = 0.0;
  double sim_time_ = 0.0;  // simulated time of the newest ground truth (±0.1 s)
  double first_stamp_ = -1.0;
  bool recording_ = false, left_mode_ = false;
  std::vector<TruthSample> samples_;
};

#ifndef QUADMPC_SIM_GAIT_TESTS
TEST_F(DaemonWithSim, StandsUpThenTheMpcHoldsTheHeightFor10Seconds) {
  auto sim = startSim();
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return have_status_ && have_truth_; }, 30s)) << logs(*sim, *daemon);
  EXPECT_EQ(mode_, kModePassive);
  // Powered up with the motors disabled: the trunk rests low.
  ASSERT_TRUE(waitFor([&] { return height_ < 0.15; }, 20s)) << height_ << logs(*sim, *daemon);
  ASSERT_EQ(ctl({"stand"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModeStandUp; }, 10s)) << logs(*sim, *daemon);
  // Joint PD to the standing pose (2 s), then the MPC takes over (STAND) and holds it.
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 30s)) << logs(*sim, *daemon);
  waitFor([] { return false; }, 1s);
  const auto s = record(10s, kModeStand);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  ASSERT_GT(s.size(), 1000u);  // 500 Hz ground truth; a loaded machine may drop some
  const Means m = means(s);
  std::printf("MPC stand, 10 s: base height %.4f..%.4f m (target %.3f), solver %.0f Hz\n", m.z_min,
              m.z_max, kBodyHeight, solver_rate_);
  EXPECT_LT(std::abs(m.z_min - kBodyHeight), 0.01);
  EXPECT_LT(std::abs(m.z_max - kBodyHeight), 0.01);
  EXPECT_GT(solver_rate_, 50.0);  // 100 Hz configured
  EXPECT_EQ(fault_mask_, 0u) << reasons_;

  // SIGTERM: damp, disable, exit 0. Disabled motors let the trunk sink back down.
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
  const auto out = daemon->output();
  EXPECT_NE(out.find("damping, then disabling the motors"), std::string::npos) << out;
  EXPECT_NE(out.find("motors disabled"), std::string::npos) << out;
  EXPECT_TRUE(waitFor([&] { return height_ < 0.15; }, 20s)) << height_ << logs(*sim, *daemon);
}

TEST_F(DaemonWithSim, ASilentMotorDampsWithTheReasonPublished) {
  auto sim = startSim(
      "name: silent\nevents:\n"
      "  - at: 3.0\n    gait_command: {mode: stand}\n"
      "  - at: 8.0\n    motor_silent: {joint: FR_thigh_joint}\n");
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 40s)) << logs(*sim, *daemon);
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeFault; }, 40s)) << logs(*sim, *daemon);
  EXPECT_NE(reasons_.find("motor"), std::string::npos) << reasons_;
  const auto out = daemon->output();
  EXPECT_NE(out.find("STAND -> DAMPING (motor timeout): motor 4 silent"), std::string::npos) << out;
  // No crash: still publishing, and a clean stop.
  have_status_ = false;
  EXPECT_TRUE(waitFor([&] { return have_status_; }, 10s));
  daemon->signal(SIGINT);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

TEST_F(DaemonWithSim, EStopFromQuadmpcCtlDampsAtOnce) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  // rt/joint_states comes at 200 Hz by the config; count over 3 s, expecting at least half
  // of 100 Hz (a loaded machine may delay the I/O thread, never the count by this much).
  dds::Topic<dds::msg::JointState> joints_topic(*participant_, dds::topics::kJointStates);
  dds::Reader<dds::msg::JointState> joints_reader(*participant_, joints_topic,
                                                  dds::Qos::telemetry(400));
  dds::Sample<dds::msg::JointState> joints;
  std::size_t joint_messages = 0, names = 0;
  waitFor(
      [&] {
        while (joints_reader.take(joints).value()) {
          ++joint_messages;
          names = dds::view(joints->name).size();
        }
        return false;
      },
      3s);
  EXPECT_GE(joint_messages, 150u) << "in 3 s";
  std::printf("rt/joint_states: %zu messages in 3 s\n", joint_messages);
  EXPECT_EQ(names, 12u);
  EXPECT_GT(bus_rx_, 1000u);  // the motors' feedback, counted per bus in the status
  ASSERT_EQ(ctl({"estop", "--reason", "test"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModeFault; }, 10s)) << logs(*sim, *daemon);
  EXPECT_NE(reasons_.find("estop"), std::string::npos) << reasons_;
  EXPECT_NE(daemon->output().find("STAND -> DAMPING (e-stop)"), std::string::npos)
      << daemon->output();
  // A stand command does not leave DAMPING; clearing the e-stop does (to OFF).
  ASSERT_EQ(ctl({"stand"}), 0);
  waitFor([] { return false; }, 1s);
  EXPECT_EQ(mode_, kModeFault);
  ASSERT_EQ(ctl({"clear-estop"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModePassive; }, 10s)) << logs(*sim, *daemon);
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

#endif  // !QUADMPC_SIM_GAIT_TESTS

#ifdef QUADMPC_SIM_GAIT_TESTS
// Trot, turn and push as real-time processes (the extra label sim-gait). This VM's host stops
// its vCPUs for 20-130 ms about twice a second, the daemon and the simulator together; the
// simulated world pauses with them (quadmpc-sim --max-catch-up). tests/lockstep checks the
// controller blacked out while the world moves on, on simulated time.
TEST_F(DaemonWithSim, TrotsAtHalfAMetrePerSecondFor20Seconds) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  auto walker = walk({"--vx", "0.5", "--duration", "40"});
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
  // 20 s of trot: the first 4 s accelerate (1 m/s² limit) and settle, the next 16 s count.
  const auto settle = record(4s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  const auto s = record(16s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  ASSERT_GT(s.size(), 1000u);
  const Means m = means(s);
  std::printf(
      "trot at 0.5 m/s: mean forward %.3f m/s, lateral %.3f m/s, yaw rate %.3f rad/s, "
      "height %.3f..%.3f m, tilt < %.3f rad, solver %.0f Hz\n",
      m.v_forward, m.v_lateral, m.yaw_rate, m.z_min, m.z_max, m.tilt_max, solver_rate_);
  EXPECT_LT(std::abs(m.v_forward - 0.5), 0.05);
  EXPECT_GT(std::min(means(settle).z_min, m.z_min), 0.2);  // no fall
  EXPECT_LT(m.tilt_max, 0.3);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
  walker->signal(SIGINT);
  walker->wait(10s);
}

TEST_F(DaemonWithSim, TurnsInPlaceAtHalfARadianPerSecond) {
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  auto walker = walk({"--yaw", "0.5", "--duration", "40"});
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
  record(3s, kModeLocomote);
  const auto s = record(10s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  const Means m = means(s);
  std::printf(
      "turn at 0.5 rad/s: mean yaw rate %.3f rad/s, forward %.3f, lateral %.3f m/s, "
      "height > %.3f m\n",
      m.yaw_rate, m.v_forward, m.v_lateral, m.z_min);
  EXPECT_LT(std::abs(m.yaw_rate - 0.5), 0.05);
  EXPECT_LT(std::abs(m.v_forward), 0.1);  // in place
  EXPECT_LT(std::abs(m.v_lateral), 0.1);
  EXPECT_GT(m.z_min, 0.2);
  walker->signal(SIGINT);
  walker->wait(10s);
}

TEST_F(DaemonWithSim, RecoversFromALateralPushWhileTrotting) {
  // The scenario drives the session on simulated time: stand up at 1 s, trot at 0.5 m/s from
  // 5 s, a 40 N push to the left for 0.1 s at 12 s.
  auto sim = startSim(
      "name: push\nevents:\n"
      "  - at: 1.0\n    gait_command: {mode: stand}\n"
      "  - at: 5.0\n    gait_command: {mode: locomote, gait: trot, vx: 0.5, repeat_hz: 10, "
      "until: 40}\n"
      "  - at: 12.0\n    push: {force: [0, 40, 0], duration: 0.1}\n");
  auto daemon = startDaemon();
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 60s)) << logs(*sim, *daemon);
  ASSERT_TRUE(waitFor([&] { return sim_time_ > 10.0; }, 60s)) << logs(*sim, *daemon);
  const auto all = record(10s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  // Split on simulated time: before the push, the push and its recovery, after.
  std::vector<TruthSample> before, during, after;
  for (const auto& x : all) {
    if (x.t < 11.5)
      before.push_back(x);
    else if (x.t < 12.0)
      continue;
    else if (x.t < 15.0)
      during.push_back(x);
    else if (x.t < 19.0)
      after.push_back(x);
  }
  ASSERT_FALSE(before.empty() || during.empty() || after.empty())
      << before.size() << " " << during.size() << " " << after.size() << " samples, from "
      << (all.empty() ? 0.0 : all.front().t) << " to " << sim_time_ << " s";
  const Means b = means(before), d = means(during), a = means(after);
  double peak_lateral = 0.0;
  for (const auto& x : during) peak_lateral = std::max(peak_lateral, std::abs(x.v_lateral));
  std::printf(
      "push 40 N x 0.1 s: peak lateral speed %.3f m/s; forward %.3f before, %.3f after; "
      "height > %.3f m, tilt < %.3f rad\n",
      peak_lateral, b.v_forward, a.v_forward, std::min(d.z_min, a.z_min),
      std::max(d.tilt_max, a.tilt_max));
  EXPECT_GT(peak_lateral, 0.1);  // the push was felt
  EXPECT_GT(std::min(d.z_min, a.z_min), 0.2);
  EXPECT_LT(std::max(d.tilt_max, a.tilt_max), 0.4);
  EXPECT_LT(std::abs(a.v_forward - 0.5), 0.1);  // back on its command
  EXPECT_LT(std::abs(a.v_lateral), 0.1);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
}

#endif  // QUADMPC_SIM_GAIT_TESTS

}  // namespace
