#include <quadmpc/dds/command_input.hpp>
#include <quadmpc/dds/imu_input.hpp>
#include <quadmpc/dds/topic_names.hpp>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace quadmpc::dds {

ImuInput::ImuInput(const Participant& participant)
    : topic_(participant, topics::kImu), reader_(participant, topic_, Qos::telemetry(4)) {}

std::optional<ImuSample> ImuInput::poll() {
  std::optional<ImuSample> newest;
  for (;;) {
    const Result<bool> took = reader_.take(sample_);
    if (!took.ok()) {
      spdlog::error("imu input: {}", took.failure().message());
      return newest;
    }
    if (!took.value()) return newest;
    if (const auto reading = usable_imu_sample(*sample_)) {
      newest = reading;
      continue;
    }
    ++dropped_;
    std::uint64_t held_back = 0;
    if (drop_log_.allow(monotonic_now_ns(), held_back))
      spdlog::warn("imu input: dropped a sample with a value that is not finite ({} so far)",
                   dropped_);
  }
}

std::optional<ImuSample> usable_imu_sample(const msg::Imu& imu) noexcept {
  const ImuSample s = to_imu_sample(imu);
  // Written so that NaN fails too.
  const auto within = [](const auto& values, double bound) {
    return std::all_of(values.begin(), values.end(),
                       [bound](double v) { return std::abs(v) <= bound; });
  };
  if (!within(s.orientation_wxyz, kMaxImuQuaternionComponent) ||
      !within(s.angular_velocity, kMaxImuRate) ||
      !within(s.linear_acceleration, kMaxImuAcceleration))
    return std::nullopt;
  return s;
}

void ImuInput::attach(WaitSet& waitset, std::intptr_t token) {
  waitset.attach_reader(reader_.handle(), token);
}

}  // namespace quadmpc::dds
