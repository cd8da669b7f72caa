#pragma once
// Between generated messages and plain values. Reading functions copy numbers only; the
// `borrow` helpers point a message at caller-owned storage for writing, so filling a message
// needs no allocation and no freeing (Cyclone only reads the message during dds_write).
#include <quadmpc/dds/commands.hpp>
#include <quadmpc/dds/messages.hpp>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

namespace quadmpc::dds {

msg::Time to_time(std::int64_t ns) noexcept;
// Plain arrays as geometry_msgs values; quaternions are given w first, as Eigen prints them.
msg::Point to_point(const std::array<double, 3>& p) noexcept;
msg::Vector3 to_vector(const std::array<double, 3>& v) noexcept;
msg::Quaternion to_quaternion(const std::array<double, 4>& wxyz) noexcept;
std::int64_t to_nanoseconds(const msg::Time& time) noexcept;

TwistRequest to_request(const msg::Twist& twist) noexcept;
GaitRequest to_request(const msg::GaitCommand& command) noexcept;
msg::Twist to_twist(const Velocity& velocity) noexcept;
// The numeric fields of a GaitCommand (the header is left zeroed, frame_id empty).
msg::GaitCommand to_gait_command(const GaitParameters& gait, const Velocity& velocity) noexcept;

// An IMU reading as plain numbers, for the daemon's IMU mailbox.
struct ImuSample {
  std::int64_t stamp_ns = 0;
  std::array<double, 4> orientation_wxyz{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> angular_velocity{};     // rad/s, sensor frame
  std::array<double, 3> linear_acceleration{};  // m/s^2, sensor frame
};
ImuSample to_imu_sample(const msg::Imu& imu) noexcept;

// Points a Cyclone string field at `text` (which must outlive the write).
inline char* borrow(const std::string& text) noexcept {
  return const_cast<char*>(text.c_str());
}
inline char* borrow(const char* text) noexcept {
  return const_cast<char*>(text);
}

// Points a Cyclone sequence at caller-owned elements; `_release = false` tells Cyclone it does
// not own them.
template <class Sequence, class Element, std::size_t Extent>
void borrow(Sequence& sequence, std::span<Element, Extent> elements) noexcept {
  sequence._maximum = static_cast<std::uint32_t>(elements.size());
  sequence._length = static_cast<std::uint32_t>(elements.size());
  sequence._buffer = const_cast<std::remove_const_t<Element>*>(elements.data());
  sequence._release = false;
}

// A sequence<T> of a taken message as a span.
template <class Sequence>
auto view(const Sequence& sequence) noexcept {
  return std::span(sequence._buffer, sequence._length);
}

}  // namespace quadmpc::dds
