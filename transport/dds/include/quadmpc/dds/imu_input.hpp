#pragma once
// The daemon's IMU source: rt/imu (sensor_msgs/Imu, best effort, as ROS 2 IMU drivers publish
// it). Polled by the non-RT I/O thread, which hands the plain ImuSample to the control thread
// through the daemon's IMU mailbox.
#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/reader.hpp>
#include <quadmpc/dds/waitset.hpp>

#include <quadmpc/dds/log_rate_limiter.hpp>

#include <cstdint>
#include <optional>

namespace quadmpc::dds {

// Bounds on an IMU reading, some 30 times what IMUs measure (±2000 °/s, ±16 g): beyond them a
// reading is broken, and huge finite values overflow to infinity in the estimator's rotations.
inline constexpr double kMaxImuRate = 1000.0;               // rad/s
inline constexpr double kMaxImuAcceleration = 5000.0;       // m/s²
inline constexpr double kMaxImuQuaternionComponent = 10.0;  // normalized by the estimator

// The reading of an rt/imu sample, or nothing when one of its numbers is not finite or beyond
// the bounds above. The daemon drops such a sample: a single NaN would stay in the estimator's
// Kalman state for good (every later estimate NaN, the MPC damped until a restart). Dropped
// samples count as missing, so a driver that sends only those trips the IMU timeout.
std::optional<ImuSample> usable_imu_sample(const msg::Imu& imu) noexcept;

class ImuInput {
 public:
  explicit ImuInput(const Participant& participant);
  // The newest of the usable samples waiting (older ones are stale by the time they are read),
  // or nothing when none arrived since the last poll.
  std::optional<ImuSample> poll();
  void attach(WaitSet& waitset, std::intptr_t token);
  // Samples dropped for a number that is not finite.
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  Topic<msg::Imu> topic_;
  Reader<msg::Imu> reader_;
  Sample<msg::Imu> sample_;
  std::uint64_t dropped_ = 0;
  LogRateLimiter drop_log_{1};  // a line a second at most
};

}  // namespace quadmpc::dds
