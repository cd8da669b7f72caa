#pragma once
// One commanding participant at a time. The first participant whose gait or velocity command
// arrives takes the lease; it keeps it for as long as its commands keep coming, each renewing it
// for `lease_s`. Commands from anyone else meanwhile are refused (counted and logged, rate
// limited), so two operators cannot steer the robot in turns of a sample each. The lease passes
// on once it expires or its holder leaves the domain. The e-stop is not subject to it.
// Free of DDS (a participant is its 16-byte GUID), so it can be unit tested directly.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace quadmpc::dds {

using ParticipantGuid = std::array<std::uint8_t, 16>;

// "a1b2c3d4:…" as Cyclone prints GUIDs, for logs.
std::string to_string(const ParticipantGuid& guid);

class CommandLease {
 public:
  // lease_s <= 0: no arbitration, every participant is admitted.
  explicit CommandLease(double lease_s);

  // Whether `who` may command at `now_ns`; when it may, it holds the lease until now + lease.
  bool admit(const ParticipantGuid& who, std::int64_t now_ns);
  // The holder left the domain: the lease is free at once.
  void release() noexcept { holder_.reset(); }

  const std::optional<ParticipantGuid>& holder() const noexcept { return holder_; }
  bool held_by(const ParticipantGuid& who) const noexcept { return holder_ && *holder_ == who; }
  // Seconds since the holder last renewed the lease (for the refusal message).
  double renewed_ago_s(std::int64_t now_ns) const noexcept;
  bool enabled() const noexcept { return lease_ns_ > 0; }

 private:
  std::int64_t lease_ns_;
  std::optional<ParticipantGuid> holder_;
  std::int64_t renewed_ns_ = 0;
};

}  // namespace quadmpc::dds
