#pragma once
// The replay clock: a frame that a log player puts on every bus at each step of the log's
// time, so that a listener can run on the log's time rather than its own.
//
// Why a frame: a player such as can-utils' canplayer sends a candump log's frames at the pace
// of their stamps but does not send the stamps. A listener on a slow or stalling host (an
// emulated VM plays logs 5-20x slower than recorded) then sees the traffic stretched on its own
// clock: a silent motor seems silent for longer and the legs seem to move slower. With clock
// frames written into the log (`quadmpc-canlog clock`), the listener takes the log's time from
// the bus itself, and every frame arrives in order between the clock frames that bracket its
// stamp, whatever the pace.
//
// The frame: extended identifier kReplayClockId, 8 bytes: kReplayClockMagic, then the log's
// time in microseconds (the candump stamp), 56 bits little-endian.
#include <cstdint>
#include <optional>
#include <vector>

#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/frame.hpp"

namespace quadmpc::can {

inline constexpr std::uint32_t kReplayClockId = 0x1FFFFC10;
inline constexpr std::uint8_t kReplayClockMagic = 0xC1;
inline constexpr std::int64_t kMaxReplayClockUs = (std::int64_t{1} << 56) - 1;

// The clock frame for log time log_us (clamped to 0..kMaxReplayClockUs).
CanFrame make_replay_clock_frame(std::int64_t log_us);
// The log time a clock frame carries; nothing for any other frame.
std::optional<std::int64_t> read_replay_clock_frame(const CanFrame& frame);

// The log with clock frames: at t0, t0 + period, t0 + 2 period, ... (t0 the first stamp, up to
// the first step at or after the last stamp), one clock frame per interface of the log, stamped
// with its time and placed after every frame stamped at or before it and before any later one.
// So time advances through a silent stretch of the log too. The records are put in time order
// first (stably); clock frames already in the log are replaced. Throws std::invalid_argument
// for a period that is not positive.
std::vector<LogRecord> with_replay_clock(std::vector<LogRecord> log, std::int64_t period_us);

}  // namespace quadmpc::can
