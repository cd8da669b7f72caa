#pragma once
// The subcommands of quadmpc-canlog. Each takes its own arguments (after the subcommand name)
// and returns the process exit code: 0 success, 1 runtime failure, 2 bad usage.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace quadmpc::canlog {

int record(const std::vector<std::string>& args);
int replay(const std::vector<std::string>& args);
int decode(const std::vector<std::string>& args);
int clock(const std::vector<std::string>& args);

// "DEST=SRC" as canplayer writes its interface assignments; throws std::invalid_argument.
std::pair<std::string, std::string> parse_assignment(std::string_view text);

// Thrown for bad command lines; main prints the message and the usage.
struct UsageError {
  std::string message;
};

}  // namespace quadmpc::canlog
