#pragma once
// quadmpcd and quadmpc-sim as separate processes, for the process tests of any robot's config
// (config/<robot>.yaml): CAN over udp:// buses named after the config's buses: (ports unique to
// this test process and free when the test starts), IMU, commands and status over real Cyclone
// DDS (a domain of 231..250 locked per test process, beside the ranges tests/dds and tests/sim
// use). Commands come from quadmpc-ctl, the operator's tool; the robot is judged on the
// simulator's ground-truth topic (rt/quadmpc/sim/ground_truth).
//
// Timing is never asserted tightly: this runs on a loaded 2-core VM where the simulator itself
// falls behind by tens of milliseconds and the whole VM stalls for up to a few hundred now and
// then, so the daemon runs with a 0.2 s motor timeout and relaxed policy and IMU age limits
// (--set), the simulated motors with a 0.3 s CAN timeout (config()), and every wait has a
// generous deadline. The tests run one at a time (RUN_SERIAL): two closed loops at once would
// share two cores.
//
// The test executable defines QUADMPCD_PROGRAM, QUADMPC_SIM_PROGRAM and QUADMPC_CTL_PROGRAM (the
// programs' paths) and links quadmpc::dds, Eigen and yaml-cpp.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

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

namespace quadmpc::test {

// One ground-truth sample, in the heading frame.
struct TruthSample {
  double t = 0, z = 0, v_forward = 0, v_lateral = 0, yaw_rate = 0, tilt = 0;
};

// True when no other socket holds UDP port `port` on 127.0.0.1.
inline bool udpPortFree(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  ::close(fd);
  return bound;
}

class DaemonSimSession : public ::testing::Test {
 protected:
  // `robot`: config/<robot>.yaml with its URDF at config/robots/<robot>/robot.urdf.
  // `age_limit_s`: the daemon's safety.max_policy_age_s and imu.timeout_s.
  explicit DaemonSimSession(std::string robot = "q12", std::string age_limit_s = "1.0")
      : robot_(std::move(robot)), age_limit_s_(std::move(age_limit_s)) {}

  void SetUp() override {
    static int instance = 0;
    domain_ = lockFreeDomain(domains_[0], domains_[1]);
    ::setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    const YAML::Node source = YAML::LoadFile(source_path("config/" + robot_ + ".yaml"));
    standing_height_ = source["robot"]["standing_pose"]["base_position"][2].as<double>();
    std::vector<std::string> names;
    for (const auto& bus : source["buses"]) names.push_back(bus["name"].as<std::string>());
    ASSERT_FALSE(names.empty()) << "config/" << robot_ << ".yaml has no buses";
    ASSERT_LE(names.size(), 4u) << "config/" << robot_ << ".yaml: more buses than ports a test";
    // Four ports per test, from a range chosen by the process id, distinct per test in it; the
    // next range when another process holds one of them (the simulator must be their hub).
    const int slot = 4 * (instance++ % 4);
    int base = -1;
    for (int k = 0; k < 500 && base < 0; ++k) {
      const int candidate = 46000 + static_cast<int>((::getpid() + k) % 500) * 16 + slot;
      bool all_free = true;
      for (std::size_t b = 0; b < names.size(); ++b) {
        all_free = all_free && udpPortFree(candidate + static_cast<int>(b));
      }
      if (all_free) base = candidate;
    }
    ASSERT_GE(base, 0) << "no free udp ports in 46000..53999";
    for (std::size_t b = 0; b < names.size(); ++b) {
      buses_.push_back("--bus");
      buses_.push_back(names[b] + "=udp://127.0.0.1:" + std::to_string(base + b));
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("quadmpcd-sim-test-" + std::to_string(::getpid()) + "-" + std::to_string(instance));
    std::filesystem::create_directories(dir_);
    // As an observer when the test runs the processes under DDS Security (ROS_SECURITY_*).
    participant_ = std::make_unique<dds::Participant>(
        static_cast<dds_domainid_t>(domain_),
        dds::planSecurity(dds::securityFromEnvironment("/observer")));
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
    std::vector<std::string> argv = {
        QUADMPC_SIM_PROGRAM, "--config", config(), "--duration", std::to_string(sim_duration_s_),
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
                                     "safety.max_policy_age_s=" + age_limit_s_,
                                     "--set",
                                     "imu.timeout_s=" + age_limit_s_,
                                     "--record",
                                     (dir_ / "telemetry").string()};
    for (const auto& s : daemon_settings_) {
      argv.push_back("--set");
      argv.push_back(s);
    }
    argv.insert(argv.end(), buses_.begin(), buses_.end());
    return std::make_unique<Child>(argv, (dir_ / "daemon.log").string());
  }
  int ctl(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {QUADMPC_CTL_PROGRAM};
    argv.insert(argv.end(), args.begin(), args.end());
    Child c(argv, (dir_ / "ctl.log").string());
    return c.wait(20s);
  }
  // The robot's config, but with the simulated motors' own CAN timeout at 0.3 s instead of the
  // drivers' 0.1 s: this VM's host stops the daemon's vCPU for up to ~130 ms now and then, and
  // a real driver would then disable itself, which is not what these tests are about (the
  // daemon's hold gains carry the robot through the blackout; tests/lockstep shows that on
  // simulated time). Written once per test next to its logs; the URDF path made absolute.
  std::string config() {
    if (!config_.empty()) return config_;
    const std::string name = "config/" + robot_ + ".yaml";
    std::ifstream in(source_path(name));
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const auto replace = [&](const std::string& from, const std::string& to) {
      const auto at = s.find(from);
      if (at == std::string::npos) throw std::runtime_error(name + " has no " + from);
      s.replace(at, from.size(), to);
    };
    const std::string urdf = "robots/" + robot_ + "/robot.urdf";
    replace("urdf: " + urdf, "urdf: " + source_path("config/" + urdf));
    replace("can_timeout_s: 0.1", "can_timeout_s: 0.3");
    for (const auto& [from, to] : config_edits_) replace(from, to);
    config_ = (dir_ / (robot_ + ".yaml")).string();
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

  static constexpr std::uint8_t kModePassive = 0, kModeDamping = 1, kModeStandUp = 2,
                                kModeStand = 3, kModeLocomote = 4, kModeSitDown = 5, kModeFault = 6;

  std::string robot_, age_limit_s_;
  int sim_duration_s_ = 60;  // the simulator stops by itself after this (a test's safety net)
  // A test's own: quadmpcd --set KEY=VALUE settings, and text replacements in the config both
  // programs read (set before config() is first called).
  std::vector<std::string> daemon_settings_;
  std::vector<std::pair<std::string, std::string>> config_edits_;
  std::array<int, 2> domains_ = {231, 250};  // the range lockFreeDomain picks from
  double standing_height_ = NAN;             // robot.standing_pose.base_position z of the config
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

}  // namespace quadmpc::test
