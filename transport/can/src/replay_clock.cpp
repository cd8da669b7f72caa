#include "quadmpc/can/replay_clock.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string>

namespace quadmpc::can {

CanFrame make_replay_clock_frame(std::int64_t log_us) {
  const auto t = static_cast<std::uint64_t>(std::clamp<std::int64_t>(log_us, 0, kMaxReplayClockUs));
  CanFrame f;
  f.id = kReplayClockId;
  f.flags = kFrameExtended;
  f.len = 8;
  f.data[0] = kReplayClockMagic;
  for (int i = 0; i < 7; ++i) f.data[1 + i] = static_cast<std::uint8_t>(t >> (8 * i));
  return f;
}

std::optional<std::int64_t> read_replay_clock_frame(const CanFrame& f) {
  if (f.id != kReplayClockId || !f.extended() || f.remote() || f.error() || f.fd() || f.len != 8 ||
      f.data[0] != kReplayClockMagic)
    return std::nullopt;
  std::uint64_t t = 0;
  for (int i = 0; i < 7; ++i) t |= std::uint64_t{f.data[1 + i]} << (8 * i);
  return static_cast<std::int64_t>(t);
}

namespace {
std::int64_t stampUs(const LogRecord& r) {
  return r.seconds * 1'000'000 + r.microseconds;
}
}  // namespace

std::vector<LogRecord> with_replay_clock(std::vector<LogRecord> log, std::int64_t period_us) {
  if (period_us <= 0)
    throw std::invalid_argument("replay clock period must be positive, not " +
                                std::to_string(period_us) + " us");
  std::erase_if(log, [](const LogRecord& r) { return read_replay_clock_frame(r.frame); });
  std::stable_sort(log.begin(), log.end(),
                   [](const LogRecord& a, const LogRecord& b) { return stampUs(a) < stampUs(b); });
  std::vector<LogRecord> out;
  if (log.empty()) return out;
  std::set<std::string> interfaces;
  for (const LogRecord& r : log) interfaces.insert(r.interface);
  const std::int64_t t0 = stampUs(log.front());
  const std::int64_t steps = (stampUs(log.back()) - t0 + period_us - 1) / period_us + 1;
  out.reserve(log.size() + static_cast<std::size_t>(steps) * interfaces.size());
  std::size_t next = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const std::int64_t t = t0 + k * period_us;
    while (next < log.size() && stampUs(log[next]) <= t) out.push_back(std::move(log[next++]));
    for (const std::string& interface : interfaces) {
      LogRecord clock;
      clock.seconds = t / 1'000'000;
      clock.microseconds = static_cast<std::int32_t>(t % 1'000'000);
      clock.interface = interface;
      clock.frame = make_replay_clock_frame(t);
      out.push_back(std::move(clock));
    }
  }
  return out;
}

}  // namespace quadmpc::can
