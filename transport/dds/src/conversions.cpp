#include <quadmpc/dds/conversions.hpp>

#include <cstring>

namespace quadmpc::dds {

msg::Point to_point(const std::array<double, 3>& p) noexcept {
  return {p[0], p[1], p[2]};
}
msg::Vector3 to_vector(const std::array<double, 3>& v) noexcept {
  return {v[0], v[1], v[2]};
}
msg::Quaternion to_quaternion(const std::array<double, 4>& wxyz) noexcept {
  return {wxyz[1], wxyz[2], wxyz[3], wxyz[0]};
}

msg::Time to_time(std::int64_t ns) noexcept {
  // builtin_interfaces/Time keeps nanosec in [0, 1e9), also for times before the epoch.
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    sec -= 1;
  }
  return {static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

std::int64_t to_nanoseconds(const msg::Time& time) noexcept {
  return static_cast<std::int64_t>(time.sec) * 1'000'000'000 + time.nanosec;
}

TwistRequest to_request(const msg::Twist& t) noexcept {
  TwistRequest r;
  r.linear[0] = t.linear.x;
  r.linear[1] = t.linear.y;
  r.linear[2] = t.linear.z;
  r.angular[0] = t.angular.x;
  r.angular[1] = t.angular.y;
  r.angular[2] = t.angular.z;
  return r;
}

GaitRequest to_request(const msg::GaitCommand& c) noexcept {
  GaitRequest r;
  r.mode = c.mode;
  r.gait = c.gait;
  r.step_period = c.step_period;
  r.duty_factor = c.duty_factor;
  r.step_height = c.step_height;
  r.body_height = c.body_height;
  r.velocity = to_request(c.velocity);
  return r;
}

msg::Twist to_twist(const Velocity& v) noexcept {
  msg::Twist t{};
  t.linear.x = v.vx;
  t.linear.y = v.vy;
  t.angular.z = v.yaw_rate;
  return t;
}

msg::GaitCommand to_gait_command(const GaitParameters& gait, const Velocity& velocity) noexcept {
  msg::GaitCommand c;
  std::memset(&c, 0, sizeof c);
  c.header.frame_id = borrow("");
  c.mode = static_cast<std::uint8_t>(gait.mode);
  c.gait = static_cast<std::uint8_t>(gait.gait);
  c.step_period = gait.step_period;
  c.duty_factor = gait.duty_factor;
  c.step_height = gait.step_height;
  c.body_height = gait.body_height;
  c.velocity = to_twist(velocity);
  return c;
}

ImuSample to_imu_sample(const msg::Imu& imu) noexcept {
  ImuSample s;
  s.stamp_ns = to_nanoseconds(imu.header.stamp);
  s.orientation_wxyz = {imu.orientation.w, imu.orientation.x, imu.orientation.y, imu.orientation.z};
  s.angular_velocity = {imu.angular_velocity.x, imu.angular_velocity.y, imu.angular_velocity.z};
  s.linear_acceleration = {imu.linear_acceleration.x, imu.linear_acceleration.y,
                           imu.linear_acceleration.z};
  return s;
}

}  // namespace quadmpc::dds
