#include <quadmpc/dds/command_lease.hpp>

#include <fmt/format.h>

namespace quadmpc::dds {

std::string to_string(const ParticipantGuid& g) {
  std::string s;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i > 0 && i % 4 == 0) s += ':';
    s += fmt::format("{:02x}", g[i]);
  }
  return s;
}

CommandLease::CommandLease(double lease_s)
    : lease_ns_(lease_s > 0.0 ? static_cast<std::int64_t>(lease_s * 1e9) : 0) {}

bool CommandLease::admit(const ParticipantGuid& who, std::int64_t now_ns) {
  if (lease_ns_ <= 0) return true;
  const bool expired = !holder_ || now_ns - renewed_ns_ > lease_ns_;
  if (!expired && *holder_ != who) return false;
  holder_ = who;
  renewed_ns_ = now_ns;
  return true;
}

double CommandLease::renewed_ago_s(std::int64_t now_ns) const noexcept {
  return holder_ ? (now_ns - renewed_ns_) * 1e-9 : 0.0;
}

}  // namespace quadmpc::dds
