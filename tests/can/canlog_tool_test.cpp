// quadmpc-canlog end to end: decode's CSV for the recorded q12 log, replay and record through
// the udp:// bus (the VM tests do the same against vcan and can-utils), and usage errors.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "free_udp_port.hpp"
#include "quadmpc/can/can_bus.hpp"
#include "quadmpc/can/candump_log.hpp"
#include "test_paths.hpp"

namespace quadmpc::can {
namespace {

struct ToolRun {
  int exit_code;
  std::string output;  // stdout and stderr
};

ToolRun run_tool(const std::string& args) {
  const std::string command = std::string(QUADMPC_CANLOG) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// Functions, not globals: test discovery runs the binary without QUADMPC_SOURCE_DIR.
std::string log_path() {
  return quadmpc::test::source_path("tests/can/data/q12-front-left.log");
}
std::string config_path() {
  return quadmpc::test::source_path("config/q12.yaml");
}

TEST(CanlogTool, DecodePrintsTheHandWorkedCsv) {
  const ToolRun r = run_tool("decode " + log_path() + " --config " + config_path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Mid-scale raw values are half a step above zero: 12.5 / 65535 = 0.000191 rad,
  // 45 / 4095 = 0.010989 rad/s, 54 / 4095 = 0.013187 N*m; 0xC000 is 6.25 + 18.75 / 65535.
  EXPECT_EQ(r.output,
            "time,bus,joint,kind,q,dq,tau,kp,kd,status,mos_temp,rotor_temp\n"
            "1700000000.000000,FL,FL_hip_joint,cmd,,,,,,enable,,\n"
            "1700000000.000180,FL,FL_hip_joint,fb,0.000191,0.010989,0.013187,,,enabled,30,32\n"
            "1700000000.001000,FL,FL_thigh_joint,cmd,6.249905,22.494505,-26.993407,250.061050,"
            "1.250305,,,\n"
            "1700000000.001170,FL,FL_thigh_joint,fb,6.250286,45.000000,-54.000000,,,enabled,40,42\n"
            "1700000000.002150,FL,FL_calf_joint,fb,-12.500000,-45.000000,54.000000,,,"
            "mos-over-temperature,100,120\n"
            "1700000000.003000,FR,FR_hip_joint,fb,0.000191,0.010989,0.013187,,,enabled,30,32\n");
}

TEST(CanlogTool, DecodeWithAMapReadsAnotherInterfaceAsABus) {
  const auto dir = std::filesystem::temp_directory_path() / "quadmpc-canlog-map";
  std::filesystem::create_directories(dir);
  {
    std::ofstream out(dir / "vcan.log");
    out << "(5.000000) vcan2 013#B30000000FFF6478\n";
  }
  const ToolRun r = run_tool("decode " + (dir / "vcan.log").string() + " --config " +
                             config_path() + " --map vcan2=can2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("5.000000,RL,RL_calf_joint,fb,-12.500000"), std::string::npos)
      << r.output;
}

TEST(CanlogTool, UsageAndInputErrors) {
  ToolRun r = run_tool("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("usage: quadmpc-canlog"), std::string::npos);
  r = run_tool("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'frobnicate'"), std::string::npos);
  r = run_tool("decode " + log_path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--config"), std::string::npos);
  r = run_tool("replay " + log_path() + " --map vcan0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("DEST=SRC"), std::string::npos);
  r = run_tool("decode " + log_path() + " --config /nonexistent.yaml");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("/nonexistent.yaml"), std::string::npos);
  r = run_tool("record can7 -o /dev/null");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("'can7'"), std::string::npos);
  // A malformed log line stops decode with its line number.
  const auto bad = std::filesystem::temp_directory_path() / "quadmpc-canlog-bad.log";
  std::ofstream(bad) << "(1.000000) can0 011#00\n(1.5) can0 011#00\n";
  r = run_tool("decode " + bad.string() + " --config " + config_path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.output.find("line 2"), std::string::npos) << r.output;
}

// clock on the hand-worked log (3 ms, frames on can0 and can1): every millisecond from the first
// stamp, a clock frame per interface after the frames stamped up to it; nothing else changes.
TEST(CanlogTool, ClockWritesReplayClockFramesIntoTheLog) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("quadmpc-canlog-clocked-" + std::to_string(::getpid()) + ".log");
  ToolRun r = run_tool("clock " + log_path() + " -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("8 frames, 8 clock frames every 1000 us"), std::string::npos) << r.output;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // 1700000000000000 us = 0x060A24181E4000, and 1 ms later ...E43E8: the clock's 7 bytes after
  // C1, least significant first.
  const std::string at0 = " 1FFFFC10#C100401E18240A06\n", at1 = " 1FFFFC10#C1E8431E18240A06\n";
  const std::string want =
      "(1700000000.000000) can0 001#FFFFFFFFFFFFFFFC\n"
      "(1700000000.000000) can0" +
      at0 + "(1700000000.000000) can1" + at0 +
      "(1700000000.000180) can0 011#1180008008001E20\n"
      "(1700000000.001000) can0 002#BFFFBFF800400400\n"
      "(1700000000.001000) can0" +
      at1 + "(1700000000.001000) can1" + at1 + "(1700000000.001170) can0 012#12C000FFF000282A\n";
  EXPECT_EQ(text.substr(0, want.size()), want);
  std::filesystem::remove(out);
  r = run_tool("clock " + log_path() + " -o " + out.string() + " --period-us 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--period-us needs a positive whole number"), std::string::npos);
  r = run_tool("clock " + log_path());
  EXPECT_EQ(r.exit_code, 2);
}

TEST(CanlogTool, ReplayMapsSpeedAndLoopsOverUdp) {
  const std::string spec = test::new_udp_spec();
  auto bus = open_can_bus(spec);
  ToolRun result{};
  // The log's can0 frames span 2.3 ms; at half speed, 4.6 ms; twice.
  std::thread tool([&] {
    result =
        run_tool("replay " + log_path() + " --map " + spec + "=can0 " + "--speed 0.5 --loop 2");
  });
  std::vector<CanFrame> got;
  std::array<CanFrame, 16> batch;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (got.size() < 14 && std::chrono::steady_clock::now() < deadline) {
    bus->wait_readable(20);
    const ReceiveResult r = bus->receive(batch);
    got.insert(got.end(), batch.begin(), batch.begin() + r.received);
  }
  tool.join();
  ASSERT_EQ(result.exit_code, 0) << result.output;
  ASSERT_EQ(got.size(), 14u);  // 7 can0 frames per pass; the can1 frame is not mapped
  std::ifstream in(log_path());
  CandumpReader reader(in);
  std::vector<CanFrame> can0;
  while (auto rec = reader.next()) {
    if (rec->interface == "can0") can0.push_back(rec->frame);
  }
  ASSERT_EQ(can0.size(), 7u);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(same_content(got[i], can0[i % 7])) << i;
  // 4.6 ms at half speed (2.3 ms would mean --speed was ignored); slack for scheduling.
  EXPECT_GE(got[6].timestamp_ns - got[0].timestamp_ns, 3'500'000);
}

TEST(CanlogTool, RecordWritesACandumpLogOfTheBus) {
  const std::string spec = test::new_udp_spec();
  const auto file = std::filesystem::temp_directory_path() / "quadmpc-canlog-record.log";
  std::filesystem::remove(file);
  auto bus = open_can_bus(spec);
  ToolRun result{};
  std::thread tool(
      [&] { result = run_tool("record udp0=" + spec + " -o " + file.string() + " --count 6"); });
  // Keep talking until the recorder has its six frames (it may join after the first few).
  std::uint16_t n = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    const CanFrame f = make_classic_frame(
        0x100 + (n % 0x100),
        std::array<std::uint8_t, 2>{std::uint8_t(n >> 8), std::uint8_t(n & 0xFF)});
    bus->send({&f, 1});
    ++n;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (std::filesystem::exists(file) && std::filesystem::file_size(file) > 6 * 30) break;
  }
  tool.join();
  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream in(file);
  CandumpReader reader(in);
  std::vector<LogRecord> records;
  while (auto r = reader.next()) records.push_back(*r);
  ASSERT_EQ(records.size(), 6u);
  const int first = records[0].frame.data[0] << 8 | records[0].frame.data[1];
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i].interface, "udp0");
    const int seq = records[i].frame.data[0] << 8 | records[i].frame.data[1];
    EXPECT_EQ(seq, first + static_cast<int>(i)) << "frames missing or reordered";
    EXPECT_EQ(records[i].frame.id, 0x100u + (seq % 0x100));
    // Wall-clock stamps, as candump writes.
    EXPECT_LT(std::abs(records[i].seconds - static_cast<std::int64_t>(std::time(nullptr))), 60);
  }
}

}  // namespace
}  // namespace quadmpc::can
