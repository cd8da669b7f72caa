// quadmpc-sim --view on a virtual display (Xvfb), seen from outside as a user sees it: the
// window opens and shows the robot; its picture changes as a push moves the robot; space pauses
// the picture; the close button ends the view but not the simulation; SIGINT ends both cleanly;
// the simulator keeps real time with the window open; without a display it says so in one line
// and runs headless.
#include <X11/keysym.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <thread>

#include "dds_test_domain.hpp"
#include "quadmpc/sim/live_view.hpp"
#include "sim_process.hpp"
#include "sim_test_support.hpp"
#include "x11_display.hpp"

namespace quadmpc::sim {
namespace {

using namespace std::chrono_literals;

constexpr const char* kTitle = "quadmpc-sim";
constexpr int kCaptionRows = 60;  // the caption at the top, the key help at the bottom

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class SimView : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!live_view_built()) GTEST_SKIP() << "this build has no live view (no GLFW)";
    domain_ = quadmpc::test::lockFreeDomain();  // never a domain a daemon test listens on
    ::setenv("ROS_DOMAIN_ID", std::to_string(domain_).c_str(), 1);
    out_ = std::filesystem::temp_directory_path() /
           ("quadmpc-sim-view-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(out_);
    std::filesystem::create_directories(out_);
    config_ = test::q12_on_udp();
  }
  void TearDown() override { std::filesystem::remove_all(out_); }

  // Xvfb and a client of it, with DISPLAY set for the simulator.
  void start_display() {
    try {
      xvfb_ = std::make_unique<test::XvfbServer>(1280, 800);
    } catch (const std::runtime_error& e) {
      GTEST_SKIP() << e.what();
    }
    ::setenv("DISPLAY", xvfb_->display().c_str(), 1);
    x11_ = std::make_unique<test::X11Client>(xvfb_->display());
  }

  std::unique_ptr<test::SimProcess> start_sim(std::vector<std::string> extra) {
    std::vector<std::string> argv{
        QUADMPC_SIM_PROGRAM, "--config", quadmpc::test::source_path("config/q12.yaml"), "--out",
        out_.string(),       "--view"};
    for (const auto& bus : config_.motors.buses) {
      argv.push_back("--bus");
      argv.push_back(bus.name + "=" + bus.spec);
    }
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<test::SimProcess>(argv, stderr_path().string());
  }

  Window wait_for_window() {
    const auto window = x11_->find_window(kTitle, 20s);
    if (!window) ADD_FAILURE() << "no window; the simulator said:\n" << read_file(stderr_path());
    return window.value_or(0);
  }

  // Xvfb, then the simulator with --view and `extra`; its window once it shows (0: none).
  Window open_view(std::vector<std::string> extra) {
    start_display();
    if (IsSkipped()) return 0;
    sim_ = start_sim(std::move(extra));
    return wait_for_window();
  }

  void expect_clean_stop_on_sigint(std::chrono::seconds within = 10s) {
    sim_->signal(SIGINT);
    EXPECT_EQ(sim_->wait(within), 0) << read_file(stderr_path());
  }

  std::filesystem::path stderr_path() const { return out_ / "stderr.txt"; }

  int domain_ = 0;
  std::filesystem::path out_;
  SimConfig config_;
  std::unique_ptr<test::XvfbServer> xvfb_;
  std::unique_ptr<test::X11Client> x11_;
  std::unique_ptr<test::SimProcess> sim_;
};

TEST_F(SimView, WindowShowsTheRobotAndItsPictureChangesAsThePushMovesIt) {
  // The motors stay off: the robot folds onto its trunk within half a second, then a sideways
  // shove slides and tumbles it; the camera follows the trunk over the checkered floor.
  const auto scenario = out_ / "shove.yaml";
  std::ofstream(scenario) << "events:\n"
                             "  - at: 2.0\n"
                             "    push: {force: [0, 500, 150], torque: [8, 0, 0], duration: 0.4}\n";
  const Window window = open_view({"--scenario", scenario.string(), "--duration", "30"});
  if (IsSkipped()) return;
  ASSERT_NE(window, 0u);
  std::this_thread::sleep_for(1200ms);  // the robot has settled on its trunk
  const test::Screenshot before = x11_->grab(window);
  std::this_thread::sleep_for(2500ms);  // the push is over
  const test::Screenshot after = x11_->grab(window);
  ASSERT_EQ(before.width, 1280);
  ASSERT_EQ(before.height, 720);
  EXPECT_GT(before.orange_pixels(), 2000) << "no robot in the picture";
  EXPECT_GT(after.orange_pixels(), 2000) << "no robot in the picture";
  const long moved = before.differing_pixels(after, kCaptionRows, before.height - kCaptionRows);
  // A robot lying still draws the same picture to the pixel (see the pause test).
  EXPECT_GT(moved, 5000) << "the picture did not change as the robot moved";
  std::printf("%ld pixels changed as the robot moved\n", moved);
  expect_clean_stop_on_sigint();
}

TEST_F(SimView, SpacePausesThePictureAndAgainResumesIt) {
  const Window window = open_view({"--duration", "30"});
  if (IsSkipped()) return;
  ASSERT_NE(window, 0u);
  std::this_thread::sleep_for(500ms);
  // Running, the caption's clock moves from one screenshot to the next.
  const test::Screenshot a = x11_->grab(window);
  std::this_thread::sleep_for(400ms);
  const test::Screenshot b = x11_->grab(window);
  EXPECT_GT(a.differing_pixels(b, 0, kCaptionRows), 20);
  x11_->press_key(window, XK_space);
  std::this_thread::sleep_for(500ms);
  const test::Screenshot c = x11_->grab(window);
  std::this_thread::sleep_for(600ms);
  const test::Screenshot d = x11_->grab(window);
  EXPECT_EQ(c.differing_pixels(d, 0, c.height), 0) << "the picture moved while paused";
  x11_->press_key(window, XK_space);
  std::this_thread::sleep_for(500ms);
  const test::Screenshot e = x11_->grab(window);
  EXPECT_GT(d.differing_pixels(e, 0, kCaptionRows), 20) << "the picture did not resume";
  EXPECT_TRUE(sim_->running());
  expect_clean_stop_on_sigint();
}

TEST_F(SimView, CloseButtonEndsTheViewButNotTheSimulation) {
  const Window window = open_view({"--duration", "30"});
  if (IsSkipped()) return;
  ASSERT_NE(window, 0u);
  std::this_thread::sleep_for(500ms);
  x11_->click_close_button(window);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (x11_->window_exists(kTitle) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(50ms);
  EXPECT_FALSE(x11_->window_exists(kTitle)) << "the window did not close";
  std::this_thread::sleep_for(1s);
  ASSERT_TRUE(sim_->running()) << "closing the view stopped the simulation";
  expect_clean_stop_on_sigint();
  const std::string said = read_file(stderr_path());
  EXPECT_NE(said.find("the view was closed; the simulation runs on"), std::string::npos) << said;
}

TEST_F(SimView, SigintWithTheWindowOpenStopsCleanly) {
  const Window window = open_view({"--duration", "30"});
  if (IsSkipped()) return;
  ASSERT_NE(window, 0u);
  std::this_thread::sleep_for(1s);
  expect_clean_stop_on_sigint(5s);
  EXPECT_FALSE(x11_->window_exists(kTitle));
  const std::string said = read_file(stderr_path());
  EXPECT_NE(said.find("steps,"), std::string::npos) << said;  // the summary
  EXPECT_EQ(said.find("closed"), std::string::npos) << said;  // not the user closing it
  std::ifstream csv(out_ / "ground_truth.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_GT(rows, 300);  // 500 Hz for a second and more
}

TEST_F(SimView, KeepsRealTimeWithTheWindowOpen) {
  const Window window = open_view({"--duration", "6"});
  if (IsSkipped()) return;
  ASSERT_NE(window, 0u);
  ASSERT_EQ(sim_->wait(30s), 0);
  const std::string said = read_file(stderr_path());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(said, m, std::regex(R"(real-time factor ([0-9.]+))"))) << said;
  const double factor = std::stod(m[1]);
  EXPECT_GT(factor, 0.9) << said;
  ASSERT_TRUE(std::regex_search(said, m, std::regex(R"(the view drew ([0-9]+) frames)"))) << said;
  EXPECT_GT(std::stoi(m[1]), 30) << said;  // 5 a second at least, even in software
  std::printf("real-time factor %.2f with the window open: %s", factor, said.c_str());
}

TEST_F(SimView, WithoutADisplayItSaysSoInOneLineAndRunsHeadless) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  auto sim = start_sim({"--duration", "1"});
  ASSERT_EQ(sim->wait(20s), 0);
  const std::string said = read_file(stderr_path());
  EXPECT_NE(said.find("quadmpc-sim: --view: no display (DISPLAY is not set); running headless\n"),
            std::string::npos)
      << said;
  EXPECT_NE(said.find("1000 steps"), std::string::npos) << said;
  // That line and the summary, besides the summary's line per bus (4 on q12).
  std::size_t lines = 0, bus_lines = 0;
  std::istringstream in(said);
  for (std::string line; std::getline(in, line);) {
    ++lines;
    bus_lines += line.rfind("quadmpc-sim: bus ", 0) == 0;
  }
  EXPECT_EQ(bus_lines, 4u) << said;
  EXPECT_EQ(lines - bus_lines, 2u) << said;
}

}  // namespace
}  // namespace quadmpc::sim
