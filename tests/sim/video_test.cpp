// quadmpc-video: the demo's video rendered after the session from its recordings.
// - RecordedSession puts the daemon's files (phases, solves; CLOCK_MONOTONIC) on the simulator's
//   clock through sim_clock.csv, pause included, for the caption and the poster frame;
// - the program turns a short recorded ground truth (quadmpc-sim --fast, a shove) into an H.264
//   MP4 of the expected size and frame count (ffprobe), whose frames change as the robot moves,
//   and a poster PNG;
// - no ffmpeg, no OpenGL: one line, exit status 3, nothing written; no ground truth: an error
//   naming the file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "dds_test_domain.hpp"
#include "quadmpc/sim/sim_scene.hpp"
#include "recorded_session.hpp"
#include "sim_process.hpp"
#include "sim_test_support.hpp"
#include "video_program.hpp"

namespace quadmpc::sim {
namespace {

using namespace std::chrono_literals;

constexpr int kWidth = 1280, kHeight = 720, kFps = 30;

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The output of a shell command, or nullopt when it failed.
std::optional<std::string> output_of(const std::string& command) {
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return std::nullopt;
  std::string out;
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  return ::pclose(pipe) == 0 ? std::optional(out) : std::nullopt;
}

class SimVideo : public ::testing::Test {
 protected:
  void SetUp() override {
    // The recording's simulator publishes: on a domain no daemon test listens on.
    ::setenv("ROS_DOMAIN_ID", std::to_string(quadmpc::test::lockFreeDomain()).c_str(), 1);
    dir_ = std::filesystem::temp_directory_path() /
           ("quadmpc-video-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // 2 s of a q12 with its motors off, folding onto its trunk, then shoved at t = 1 s.
  void record_a_shove() {
    const SimConfig config = test::q12_on_udp();
    std::ofstream(dir_ / "shove.yaml")
        << "events:\n"
           "  - at: 1.0\n"
           "    push: {force: [0, 500, 150], torque: [8, 0, 0], duration: 0.4}\n";
    std::vector<std::string> argv{QUADMPC_SIM_PROGRAM,
                                  "--config",
                                  config_path(),
                                  "--fast",
                                  "--duration",
                                  "2",
                                  "--out",
                                  dir_.string(),
                                  "--scenario",
                                  (dir_ / "shove.yaml").string()};
    for (const auto& bus : config.motors.buses) {
      argv.push_back("--bus");
      argv.push_back(bus.name + "=" + bus.spec);
    }
    test::SimProcess sim(argv);
    ASSERT_EQ(sim.wait(60s), 0);
  }

  std::optional<int> run_video(std::vector<std::string> extra) {
    std::vector<std::string> argv{QUADMPC_VIDEO_PROGRAM, "--config", config_path(), dir_.string()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    test::SimProcess video(argv, (dir_ / "video.txt").string());
    return video.wait(120s);
  }

  static std::string config_path() { return quadmpc::test::source_path("config/q12.yaml"); }

  std::filesystem::path dir_;
};

TEST_F(SimVideo, SessionPutsTheDaemonsFilesOnTheSimulatorsClockForTheCaption) {
  record_a_shove();
  // The daemon's side, made up: the simulator started at CLOCK_MONOTONIC 1000 s and its world
  // paused for 0.5 s at simulated t = 1 s.
  std::ofstream(dir_ / "sim_clock.csv") << "t,monotonic_s\n0.0,1000.0\n1.0,1001.5\n";
  std::ofstream(dir_ / "phases.csv") << "t,phase,command\n"
                                        "1000.5,stand,\"quadmpc-ctl stand\"\n"
                                        "1001.6,walk,\"quadmpc-ctl walk --vx 0.3, slowly\"\n"
                                        "1001.9,stop,\"quadmpc-ctl stand\"\n";
  std::ofstream solves(dir_ / "solves.csv");
  solves << "t,seq,solve_ms,cost,gap_norm,vx_cmd,vy_cmd,yaw_rate_cmd,gait,contacts,warm\n";
  for (int k = 0; k < 30; ++k) {  // 10 Hz from 1000.5 s; 0.3 m/s from 1001.6 s
    const double t = 1000.5 + 0.1 * k;
    solves << t << "," << k << ",5,1,0," << (t >= 1001.6 - 1e-9 ? 0.3 : 0.0) << ",0,0.1,1,15,1\n";
  }
  solves.close();

  const SimConfig config = load_sim_config(config_path());
  const MujocoRobot robot = load_sim_scene(config, sim_terrain(config));
  const RecordedSession session(dir_.string(), robot, config.robot.feet);
  // 1 s before the stand (simulated 0.5 s) would be before the recording: its start.
  EXPECT_DOUBLE_EQ(session.start(), 0.0);
  EXPECT_NEAR(session.end(), 1.998, 1e-9);  // the last 500 Hz row
  // The walk: simulated 1.1 s (after the pause) to 1.4 s.
  EXPECT_NEAR(session.poster_time(), 1.25, 1e-9);

  const CaptionFields before = session.caption_at(0.3);  // 1000.3 s, before the stand
  EXPECT_EQ(before.phase, "");
  EXPECT_FALSE(before.command);
  const CaptionFields walking = session.caption_at(1.25);  // 1001.75 s
  EXPECT_EQ(walking.phase, "walk");
  ASSERT_TRUE(walking.command);
  EXPECT_DOUBLE_EQ(walking.command->x(), 0.3);
  EXPECT_DOUBLE_EQ(walking.command->z(), 0.1);
  ASSERT_TRUE(walking.solver_rate_hz);
  EXPECT_DOUBLE_EQ(*walking.solver_rate_hz, 10.0);
  EXPECT_EQ(session.caption_at(1.45).phase, "stop");

  // The pose: the base and the joints from the CSV's row, in MuJoCo's qpos layout.
  const SceneState start = session.state_at(0.0);
  ASSERT_EQ(start.qpos.size(), static_cast<std::size_t>(robot.model->nq));
  EXPECT_DOUBLE_EQ(start.qpos[static_cast<std::size_t>(robot.base_qpos + 2)], 0.2848);
  EXPECT_DOUBLE_EQ(start.qpos[static_cast<std::size_t>(robot.base_qpos + 3)], 1.0);  // w
  const int thigh = robot.joint_index("FL_thigh_joint");
  EXPECT_DOUBLE_EQ(start.qpos[static_cast<std::size_t>(robot.joint_qpos[thigh])], 0.9);
  ASSERT_EQ(start.foot_forces.size(), 4u);
  EXPECT_GT(start.foot_forces[0].z(), 0.0);
}

TEST_F(SimVideo, RendersAShortRecordingIntoAnMp4OfTheExpectedSizeWhoseFramesFollowTheRobot) {
  if (!output_of("ffprobe -version >/dev/null 2>&1")) GTEST_SKIP() << "no ffprobe (ffmpeg)";
  record_a_shove();
  const auto status = run_video({});
  const std::string said = read_file(dir_ / "video.txt");
  if (status == kVideoUnavailable) GTEST_SKIP() << said;
  ASSERT_EQ(status, 0) << said;

  // The frame count the recording calls for: 30 per simulated second over its rows.
  std::ifstream csv(dir_ / "ground_truth.csv");
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  const double last_t = std::stod(last.substr(0, last.find(',')));
  const int expected_frames = static_cast<int>(std::floor(last_t * kFps + 1e-9)) + 1;

  const auto probe = output_of(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,width,height,r_frame_rate,nb_read_frames -of csv=p=0 " +
      (dir_ / "demo.mp4").string());
  ASSERT_TRUE(probe);
  EXPECT_EQ(*probe, "h264,1280,720,30/1," + std::to_string(expected_frames) + "\n");

  // The frames, decoded small: while the robot lies still (0.6 s to 0.9 s) the picture below
  // the caption stays; the shove changes it.
  const int w = 160, h = 90;
  const auto raw = output_of("ffmpeg -v error -i " + (dir_ / "demo.mp4").string() +
                             " -vf scale=160:90 -f rawvideo -pix_fmt gray -");
  ASSERT_TRUE(raw);
  ASSERT_EQ(raw->size(), static_cast<std::size_t>(expected_frames) * w * h);
  const auto changed = [&](int a, int b) {
    int n = 0;
    for (int p = w * 12; p < w * h; ++p) {  // below the caption
      n += std::abs(int{static_cast<unsigned char>((*raw)[a * w * h + p])} -
                    int{static_cast<unsigned char>((*raw)[b * w * h + p])}) > 24;
    }
    return n;
  };
  EXPECT_LT(changed(18, 27), 30) << "the picture moved while the robot lay still";  // 13
  EXPECT_GT(changed(27, 50), 100) << "the picture did not follow the shove";        // 219 measured

  // The poster: a PNG of the video's size.
  const std::string png = read_file(dir_ / "demo.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  EXPECT_EQ(be32(16), kWidth);
  EXPECT_EQ(be32(20), kHeight);
  EXPECT_NE(said.find(std::to_string(expected_frames) + " frames"), std::string::npos) << said;
}

TEST_F(SimVideo, WithoutFfmpegItSaysSoInOneLineAndWritesNothing) {
  record_a_shove();
  EXPECT_EQ(run_video({"--ffmpeg", (dir_ / "no-such-ffmpeg").string()}), kVideoUnavailable);
  const std::string said = read_file(dir_ / "video.txt");
  EXPECT_EQ(said.rfind("quadmpc-video: no video: cannot start ", 0), 0u) << said;
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "demo.mp4"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "demo.png"));
}

TEST_F(SimVideo, WithoutOpenGlItSaysSoInOneLineAndWritesNothing) {
  record_a_shove();
  // No EGL vendor library: what a machine without a usable GL driver looks like to glvnd.
  ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", (dir_ / "no-such-vendor.json").c_str(), 1);
  const auto status = run_video({});
  ::unsetenv("__EGL_VENDOR_LIBRARY_FILENAMES");
  EXPECT_EQ(status, kVideoUnavailable);
  const std::string said = read_file(dir_ / "video.txt");
  EXPECT_EQ(said.rfind("quadmpc-video: no video: ", 0), 0u) << said;
  EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "demo.mp4"));
}

TEST_F(SimVideo, WithoutAGroundTruthItIsAnErrorNamingTheFile) {
  EXPECT_EQ(run_video({}), kVideoFailed);
  const std::string said = read_file(dir_ / "video.txt");
  EXPECT_NE(said.find("ground_truth.csv"), std::string::npos) << said;
}

}  // namespace
}  // namespace quadmpc::sim
