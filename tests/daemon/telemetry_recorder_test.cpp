// quadmpcd --record's CSV files: what they hold, and a full disk (the files point at /dev/full,
// which refuses every write with ENOSPC) stopping the recording with the file and the reason
// named, instead of leaving it silently cut short (issue 18, host faults).
#include "quadmpc/daemon/telemetry_recorder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace quadmpc::daemon {
namespace {

namespace fs = std::filesystem;

fs::path freshDirectory(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("quadmpc-recorder-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

TelemetryRecord tickAt(int k) {
  TelemetryRecord r;
  r.tick = static_cast<std::uint64_t>(k);
  r.t_ns = 1'000'000'000 + std::int64_t{k} * 1'000'000;
  r.base_position = {0.1f * static_cast<float>(k), 0.0f, 0.285f};
  return r;
}

int lines(const fs::path& file) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

TEST(TelemetryRecorder, WritesAHeaderAndARowPerRecord) {
  const fs::path dir = freshDirectory("rows");
  {
    TelemetryRecorder recorder(dir.string());
    for (int k = 0; k < 250; ++k) recorder.tick(tickAt(k));
    SolveRecord s;
    s.seq = 7;
    s.solve_ns = 2'500'000;
    recorder.solve(s);
    recorder.flush();
    EXPECT_FALSE(recorder.failed()) << recorder.failure();
  }
  EXPECT_EQ(lines(dir / "control.csv"), 251);
  EXPECT_EQ(lines(dir / "solves.csv"), 2);
  std::ifstream control(dir / "control.csv");
  std::string header, first;
  std::getline(control, header);
  std::getline(control, first);
  EXPECT_EQ(header.rfind("t,lateness_us,state,", 0), 0u) << header;
  EXPECT_EQ(first.rfind("1.000000,", 0), 0u) << first;
  fs::remove_all(dir);
}

TEST(TelemetryRecorder, AFullDiskStopsTheRecordingAndSaysWhy) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  const fs::path dir = freshDirectory("full");
  fs::create_directories(dir);
  fs::create_symlink("/dev/full", dir / "control.csv");
  fs::create_symlink("/dev/full", dir / "solves.csv");
  TelemetryRecorder recorder(dir.string());
  // 10 s of ticks: far more than one file buffer, so the writes reach the "disk".
  for (int k = 0; k < 10'000 && !recorder.failed(); ++k) recorder.tick(tickAt(k));
  recorder.flush();
  ASSERT_TRUE(recorder.failed()) << "every write to /dev/full fails: the recorder did not notice";
  EXPECT_NE(recorder.failure().find("control.csv: No space left on device"), std::string::npos)
      << recorder.failure();
  // Later records are dropped quietly (the I/O thread has logged the failure once).
  const std::string first = recorder.failure();
  for (int k = 0; k < 100; ++k) recorder.tick(tickAt(k));
  recorder.solve(SolveRecord{});
  recorder.flush();
  EXPECT_EQ(recorder.failure(), first);
  fs::remove_all(dir);
}

TEST(TelemetryRecorder, ADirectoryThatCannotBeMadeIsRefusedWithItsPath) {
  try {
    TelemetryRecorder recorder("/dev/null/record");
    ADD_FAILURE() << "a directory under /dev/null was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/null/record"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadmpc::daemon
