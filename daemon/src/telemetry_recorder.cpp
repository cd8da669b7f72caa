#include "quadmpc/daemon/telemetry_recorder.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace quadmpc::daemon {
namespace {

std::ofstream openCsv(const std::filesystem::path& path, const char* header) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << header << '\n';
  return out;
}

// CLOCK_MONOTONIC seconds to the microsecond: the stream's default 6 significant digits would
// round an uptime of hours to 0.1 s.
std::string seconds(std::int64_t t_ns) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", static_cast<double>(t_ns) * 1e-9);
  return text;
}

}  // namespace

TelemetryRecorder::TelemetryRecorder(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory, ec);
  if (ec) throw std::runtime_error("cannot create " + directory + ": " + ec.message());
  const std::filesystem::path dir(directory);
  // The decoded joint positions (model joint order) come last, so older readers still work.
  control_ = openCsv(dir / "control.csv",
                     "t,lateness_us,state,contacts,policy_seq,flags,x,y,z,vx,vy,vz,qx,qy,qz,qw,"
                     "q0,q1,q2,q3,q4,q5,q6,q7,q8,q9,q10,q11");
  solves_ = openCsv(dir / "solves.csv",
                    "t,seq,solve_ms,cost,gap_norm,vx_cmd,vy_cmd,yaw_rate_cmd,gait,contacts,warm");
}

void TelemetryRecorder::check(const std::ofstream& out, const char* name) {
  if (out || failed()) return;
  // libstdc++'s file buffer leaves the failed write(2)'s errno in place.
  const int err = errno;
  failure_ = directory_ + "/" + name + ": " + (err != 0 ? std::strerror(err) : "write failed");
}

void TelemetryRecorder::tick(const TelemetryRecord& r) {
  if (failed()) return;
  errno = 0;
  control_ << seconds(r.t_ns) << ',' << r.lateness_ns * 1e-3 << ',' << int{r.safety_state} << ','
           << int{r.contacts} << ',' << r.policy_seq << ',' << r.evaluator_flags;
  for (float x : r.base_position) control_ << ',' << x;
  for (float x : r.base_velocity) control_ << ',' << x;
  for (float x : r.base_orientation) control_ << ',' << x;
  for (float x : r.q) control_ << ',' << x;
  control_ << '\n';
  check(control_, "control.csv");
}

void TelemetryRecorder::solve(const SolveRecord& r) {
  if (failed()) return;
  errno = 0;
  solves_ << seconds(r.t_ns) << ',' << r.seq << ',' << r.solve_ns * 1e-6 << ',' << r.cost << ','
          << r.gap_norm << ',' << r.vx_cmd << ',' << r.vy_cmd << ',' << r.yaw_rate_cmd << ','
          << int{r.gait} << ',' << int{r.contacts} << ',' << int{r.warm} << '\n';
  check(solves_, "solves.csv");
}

void TelemetryRecorder::flush() {
  if (failed()) return;
  errno = 0;
  control_.flush();
  check(control_, "control.csv");
  solves_.flush();
  check(solves_, "solves.csv");
}

}  // namespace quadmpc::daemon
