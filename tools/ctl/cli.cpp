#include "cli.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace quadmpc::ctl {

Cli::Cli(int argc, char** argv, const std::set<std::string>& switches) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) == 0 && arg.size() > 2) {
      const std::string name = arg.substr(2);
      if (switches.count(name) != 0) {
        flags_[name] = "";
      } else if (i + 1 < argc) {
        flags_[name] = argv[++i];
      } else {
        throw UsageError("--" + name + " needs a value");
      }
    } else if (arg == "-h") {
      flags_["help"] = "";
    } else if (command_.empty()) {
      command_ = arg;
    } else {
      positional_.push_back(arg);
    }
  }
}

bool Cli::has(const std::string& flag) const {
  return flags_.count(flag) != 0;
}

double Cli::number(const std::string& flag, double fallback) const {
  const auto it = flags_.find(flag);
  if (it == flags_.end()) return fallback;
  char* end = nullptr;
  const double value = std::strtod(it->second.c_str(), &end);
  if (it->second.empty() || *end != '\0' || !std::isfinite(value)) {
    throw UsageError("--" + flag + " needs a finite number, not '" + it->second + "'");
  }
  return value;
}

long Cli::integer(const std::string& flag, long fallback) const {
  const auto it = flags_.find(flag);
  if (it == flags_.end()) return fallback;
  long value = 0;
  const char* first = it->second.data();
  const char* last = first + it->second.size();
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec != std::errc() || ptr != last || value < 0) {
    throw UsageError("--" + flag + " needs a non-negative integer, not '" + it->second + "'");
  }
  return value;
}

std::string Cli::text(const std::string& flag, const std::string& fallback) const {
  const auto it = flags_.find(flag);
  return it == flags_.end() ? fallback : it->second;
}

void Cli::allow_only(const std::set<std::string>& allowed) const {
  // Every command talks DDS, so every command takes the security options.
  static const std::set<std::string> common = {"keystore", "enclave"};
  for (const auto& [name, value] : flags_) {
    if (allowed.count(name) == 0 && common.count(name) == 0)
      throw UsageError("unknown option --" + name);
  }
}

}  // namespace quadmpc::ctl
