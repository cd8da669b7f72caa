// clock: a candump log with replay clock frames, so that `quadmpcd --replay --replay-clock log`
// runs on the log's time whatever plays it (transport/can replay_clock.hpp).
#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

#include "commands.hpp"
#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/replay_clock.hpp"

namespace quadmpc::canlog {

int clock(const std::vector<std::string>& args) {
  std::string in_path, out_path;
  long long period_us = 1000;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{a + " needs a value"};
      return args[++i];
    };
    if (a == "-o") {
      out_path = value();
    } else if (a == "--period-us") {
      const std::string& v = value();
      std::size_t used = 0;
      try {
        period_us = std::stoll(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != v.size() || period_us <= 0)
        throw UsageError{"--period-us needs a positive whole number, not '" + v + "'"};
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError{"clock: unknown option " + a};
    } else if (in_path.empty()) {
      in_path = a;
    } else {
      throw UsageError{"clock: only one FILE"};
    }
  }
  if (in_path.empty() || out_path.empty()) throw UsageError{"clock: FILE and -o OUT are required"};

  std::ifstream in(in_path);
  if (!in) throw std::runtime_error("cannot read '" + in_path + "'");
  can::CandumpReader reader(in);
  std::vector<can::LogRecord> log;
  while (auto r = reader.next()) log.push_back(std::move(*r));
  const std::size_t frames = log.size();
  const std::vector<can::LogRecord> clocked = can::with_replay_clock(std::move(log), period_us);
  std::ofstream out(out_path);
  if (!out) throw std::runtime_error("cannot write '" + out_path + "'");
  can::CandumpWriter writer(out);
  for (const can::LogRecord& r : clocked) writer.write(r);
  out.flush();
  if (!out) throw std::runtime_error("writing '" + out_path + "' failed");
  fmt::print(stderr, "{}: {} frames, {} clock frames every {} us\n", out_path, frames,
             clocked.size() - frames, period_us);
  return 0;
}

}  // namespace quadmpc::canlog
