#include <quadmpc/dds/command_input.hpp>
#include <quadmpc/dds/conversions.hpp>
#include <quadmpc/dds/topic_names.hpp>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <ctime>

namespace quadmpc::dds {

CommandInput::CommandInput(const Participant& participant, CommandFilter& filter)
    : filter_(filter),
      lease_(filter.limits().command_lease_s),
      cmd_vel_topic_(participant, topics::kCmdVel),
      gait_topic_(participant, topics::kGaitCommand),
      estop_topic_(participant, topics::kEStop),
      cmd_vel_(participant, cmd_vel_topic_, Qos::command()),
      gait_(participant, gait_topic_, Qos::command()),
      estop_(participant, estop_topic_, Qos::command()) {}

namespace {
// A failed take is unusual (the reader was deleted under us); log it and carry on.
bool took(const Result<bool>& result) {
  if (result.ok()) return result.value();
  spdlog::error("command input: {}", result.failure().message());
  return false;
}
}  // namespace

std::size_t CommandInput::poll(std::int64_t now_ns) {
  std::size_t taken = 0;
  dds_sample_info_t info{};
  // E-stop first: if an e-stop and a walk command arrive together, the e-stop wins. Anyone
  // allowed to publish it (the operator and estop roles under DDS Security) is obeyed.
  while (took(estop_.take(estop_sample_))) {
    filter_.on_estop(estop_sample_->engage, now_ns);
    ++taken;
  }
  while (took(gait_.take(gait_sample_, &info))) {
    if (admitted(gait_.handle(), info.publication_handle, "gait_cmd", now_ns))
      filter_.on_gait(to_request(*gait_sample_), now_ns);
    ++taken;
  }
  while (took(cmd_vel_.take(twist_sample_, &info))) {
    if (admitted(cmd_vel_.handle(), info.publication_handle, "cmd_vel", now_ns))
      filter_.on_velocity(to_request(*twist_sample_), now_ns);
    ++taken;
  }
  return taken;
}

bool CommandInput::admitted(dds_entity_t reader, dds_instance_handle_t writer,
                            std::string_view what, std::int64_t now_ns) {
  if (!lease_.enabled()) return true;
  const ParticipantGuid who = participantOf(reader, writer);
  if (lease_.admit(who, now_ns)) return true;
  // The holder may have left without its lease running out (a quadmpc-ctl that exited).
  if (!present(*lease_.holder())) {
    spdlog::info("command lease: holder {} left the domain; {} takes it",
                 to_string(*lease_.holder()), to_string(who));
    lease_.release();
    return lease_.admit(who, now_ns);
  }
  const std::string reason =
      fmt::format("participant {} holds the command lease (renewed {:.2f} s ago); {} refused",
                  to_string(*lease_.holder()), lease_.renewed_ago_s(now_ns), to_string(who));
  filter_.count_refusal(what, reason);
  std::uint64_t held_back = 0;
  if (refusal_log_.allow(now_ns, held_back))
    spdlog::warn(
        "refused {}: {}{}", what, reason,
        held_back > 0 ? fmt::format(" ({} more refused since the last line)", held_back) : "");
  return false;
}

ParticipantGuid CommandInput::participantOf(dds_entity_t reader, dds_instance_handle_t writer) {
  if (const auto it = writers_.find(writer); it != writers_.end()) return it->second;
  ParticipantGuid guid{};
  if (dds_builtintopic_endpoint_t* data = dds_get_matched_publication_data(reader, writer)) {
    std::memcpy(guid.data(), data->participant_key.v, guid.size());
    dds_builtintopic_free_endpoint(data);
  } else {
    // The writer is gone already (it wrote and left). Its handle stands in for the participant:
    // it matches no one present, so it never blocks a live commander for longer than a lease.
    std::memcpy(guid.data(), &writer, sizeof writer);
    return guid;
  }
  if (writers_.size() > 1024) writers_.clear();  // writers come and go; keep the cache bounded
  writers_.emplace(writer, guid);
  return guid;
}

bool CommandInput::present(const ParticipantGuid& who) {
  for (const dds_entity_t reader : {gait_.handle(), cmd_vel_.handle()}) {
    dds_instance_handle_t handles[64];
    const dds_return_t n = dds_get_matched_publications(reader, handles, 64);
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 64); ++i) {
      if (participantOf(reader, handles[i]) == who) return true;
    }
  }
  return false;
}

void CommandInput::attach(WaitSet& waitset, std::intptr_t token) {
  waitset.attach_reader(estop_.handle(), token);
  waitset.attach_reader(gait_.handle(), token);
  waitset.attach_reader(cmd_vel_.handle(), token);
}

std::int64_t monotonic_now_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace quadmpc::dds
