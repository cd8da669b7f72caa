#pragma once
// What the log says about accepted commands. A joystick or `quadmpc-ctl walk` repeats its
// command at 10 Hz, and each repetition is accepted: logged one by one, a 15-minute soak wrote
// 600 lines a minute of the same command. So a command is logged when its mode, gait or e-stop
// changes, at once; a change of velocity alone at most once a second (the newest one, when the
// second is up); a repeat never, but counted into the next line.
#include <cstdint>
#include <optional>
#include <string>

#include "quadmpc/dds/commands.hpp"

namespace quadmpc::daemon {

class CommandLog {
 public:
  // An accepted command at now_ns (CLOCK_MONOTONIC): the line to log, if any.
  std::optional<std::string> accepted(const dds::CommandSnapshot& command, std::int64_t now_ns);
  // Called every loop: the velocity change held back, once its second is up.
  std::optional<std::string> poll(std::int64_t now_ns);

 private:
  std::string line(const dds::CommandSnapshot& c);

  bool have_logged_ = false;
  dds::CommandSnapshot logged_{};  // the command of the last line
  std::int64_t logged_ns_ = 0;
  bool pending_ = false;  // a velocity change not yet logged
  dds::CommandSnapshot pending_command_{};
  std::uint64_t repeats_ = 0;  // accepted since the last line without a line of their own
};

}  // namespace quadmpc::daemon
