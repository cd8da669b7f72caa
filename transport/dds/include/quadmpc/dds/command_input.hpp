#pragma once
// The daemon's command inputs over DDS: readers for rt/cmd_vel, rt/quadmpc/gait_cmd and
// rt/quadmpc/estop, drained into a CommandFilter. Gait and velocity commands pass the
// CommandLease first (one commanding participant at a time); the e-stop always goes through. Runs
// on the non-real-time I/O thread; the daemon copies filter.snapshot() into its own mailbox for the
// solver and control threads.
#include <quadmpc/dds/command_filter.hpp>
#include <quadmpc/dds/command_lease.hpp>
#include <quadmpc/dds/messages.hpp>
#include <quadmpc/dds/reader.hpp>
#include <quadmpc/dds/waitset.hpp>

#include <cstddef>
#include <cstdint>
#include <map>
#include <string_view>

namespace quadmpc::dds {

class CommandInput {
 public:
  // `filter` must outlive this object.
  CommandInput(const Participant& participant, CommandFilter& filter);

  // Takes every waiting command, in order per topic, stamping each with `now_ns`
  // (CLOCK_MONOTONIC). Returns how many samples were taken (accepted or not).
  std::size_t poll(std::int64_t now_ns);

  // Makes `waitset` wake when any command topic has data.
  void attach(WaitSet& waitset, std::intptr_t token);

  const CommandLease& lease() const noexcept { return lease_; }

 private:
  // Whether the writer of a sample may command now (the lease), counting and logging a refusal.
  bool admitted(dds_entity_t reader, dds_instance_handle_t writer, std::string_view what,
                std::int64_t now_ns);
  ParticipantGuid participantOf(dds_entity_t reader, dds_instance_handle_t writer);
  bool present(const ParticipantGuid& who);

  CommandFilter& filter_;
  CommandLease lease_;
  std::map<dds_instance_handle_t, ParticipantGuid> writers_;  // writer -> its participant
  LogRateLimiter refusal_log_{1};  // a contender that keeps publishing: a line a second
  Topic<msg::Twist> cmd_vel_topic_;
  Topic<msg::GaitCommand> gait_topic_;
  Topic<msg::EStop> estop_topic_;
  Reader<msg::Twist> cmd_vel_;
  Reader<msg::GaitCommand> gait_;
  Reader<msg::EStop> estop_;
  Sample<msg::Twist> twist_sample_;
  Sample<msg::GaitCommand> gait_sample_;
  Sample<msg::EStop> estop_sample_;
};

// CLOCK_MONOTONIC in nanoseconds, the project's clock.
std::int64_t monotonic_now_ns() noexcept;

}  // namespace quadmpc::dds
