// The IMU faults of the fault campaign (issue 18), on simulated time so that the detection
// latencies repeat exactly: q12 trots at 0.5 m/s with the shipped config (imu.timeout_s 0.05)
// and at t = 5 s its IMU drops out, freezes (repeats one reading exactly) or spikes. Each row of
// daemon/README.md's fault table ("Faults") is one test here; each prints its measured reaction.
#include "lockstep.hpp"
#include "lockstep_test_support.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "quadmpc/daemon/safety_machine.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

constexpr double kFaultAt = 5.0;

Options trotWithImuFault(Event::Imu kind, double duration, double spike = 0.0) {
  static int instance = 0;
  Options o;
  o.config = test::source_path("config/q12.yaml");
  o.duration = 8.0;
  o.udp_port_base = 41000 + static_cast<int>(::getpid() % 400) * 20 + 4 * (instance++ % 5);
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  o.events.push_back(locomote(2.5, 0.5, 0.0));
  Event fault;
  fault.t = kFaultAt;
  fault.kind = Event::Kind::ImuFault;
  fault.imu = kind;
  fault.duration = duration;
  fault.spike = spike;
  o.events.push_back(fault);
  return o;
}

// When the robot first reached DAMPING after the fault, and the transition's text (-1: never).
double dampedAt(const Result& r, std::string* why) {
  for (const auto& s : r.samples) {
    if (s.t >= kFaultAt && s.state == static_cast<int>(SafetyState::Damping)) {
      for (const auto& t : r.transitions)
        if (t.find("DAMPING") != std::string::npos && why != nullptr) *why = t;
      return s.t;
    }
  }
  return -1.0;
}

TEST(ImuFaults, ATwentyMillisecondDropoutIsRiddenThrough) {
  const Result r = run(trotWithImuFault(Event::Imu::Dropout, 0.020));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU dropout 20 ms: %s, forward %.3f m/s after it\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.vx);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.2);
}

TEST(ImuFaults, ATwoHundredMillisecondDropoutDampsAfterTheTimeout) {
  const Result r = run(trotWithImuFault(Event::Imu::Dropout, 0.200));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("IMU dropout 200 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << transitions(r);
  // The timeout is 50 ms; the last sample came at most a millisecond before the fault.
  EXPECT_GE(at - kFaultAt, 0.049);
  EXPECT_LE(at - kFaultAt, 0.053);
  EXPECT_NE(why.find("no IMU sample"), std::string::npos) << why;
}

TEST(ImuFaults, AFrozenImuIsTakenForASilentOneAndDamps) {
  const Result r = run(trotWithImuFault(Event::Imu::Freeze, 0.200));
  std::string why;
  const double at = dampedAt(r, &why);
  std::printf("IMU frozen 200 ms: DAMPING after %.1f ms (%s)\n", (at - kFaultAt) * 1e3,
              why.c_str());
  ASSERT_GE(at, kFaultAt) << "a frozen IMU went unnoticed\n" << transitions(r);
  EXPECT_LE(at - kFaultAt, 0.053);
  EXPECT_NE(why.find("IMU frozen"), std::string::npos) << why;
}

TEST(ImuFaults, ABriefFrozenStretchShorterThanTheTimeoutIsRiddenThrough) {
  const Result r = run(trotWithImuFault(Event::Imu::Freeze, 0.020));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU frozen 20 ms: %s\n", after.all_in_state ? "rode through" : "left LOCOMOTE");
  EXPECT_TRUE(after.all_in_state) << transitions(r);
}

TEST(ImuFaults, ASpikeOfTenMillisecondsIsRiddenThrough) {
  // +5 rad/s on every gyro axis and +50 m/s² on every accelerometer axis for 10 ms.
  const Result r = run(trotWithImuFault(Event::Imu::Spike, 0.010, 5.0));
  const Window after = window(r, kFaultAt, 8.0, SafetyState::Locomote);
  std::printf("IMU spike 10 ms: %s, height %.3f..%.3f m, tilt < %.3f rad after it\n",
              after.all_in_state ? "rode through" : "left LOCOMOTE", after.z_min, after.z_max,
              after.tilt);
  EXPECT_TRUE(after.all_in_state) << transitions(r);
  EXPECT_GT(after.z_min, 0.2);
}

}  // namespace
}  // namespace quadmpc::lockstep
