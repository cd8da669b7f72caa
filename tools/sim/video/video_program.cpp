#include "video_program.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ffmpeg_pipe.hpp"
#include "quadmpc/sim/offscreen_renderer.hpp"
#include "quadmpc/sim/sim_scene.hpp"
#include "recorded_session.hpp"

namespace quadmpc::sim {

const char* video_usage() {
  return R"(usage: quadmpc-video --config FILE [options] DIR

Renders a finished tools/demo session into an H.264 MP4, offscreen (EGL, no display needed) and
after the session, from the recordings in DIR: ground_truth.csv (the robot), and phases.csv,
solves.csv and sim_clock.csv for the caption (phase, command, speed, solver rate). The camera
follows the trunk. Also writes a poster frame (PNG) from the middle of the walk.

options:
  --config FILE   the robot's config the session ran (for its scene: URDF, feet, terrain)
  --out FILE      the video (default DIR/demo.mp4)
  --poster FILE   the poster frame (default DIR/demo.png)
  --ffmpeg PATH   the encoder (default: ffmpeg on PATH; Debian: apt-get install ffmpeg)
  --fps N         frames per simulated second (default 30)
  --size WxH      frame size (default 1280x720)
  --help          this text

Exit status: 0 done, 1 error, 2 bad command line, 3 no ffmpeg or no OpenGL (a one-line
message; nothing written).
)";
}

namespace {
int parse_int(const std::string& option, const std::string& text, int lo, int hi) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || value < lo || value > hi) {
    throw VideoUsageError(option + ": expected " + std::to_string(lo) + ".." + std::to_string(hi) +
                          ", got '" + text + "'");
  }
  return value;
}
}  // namespace

VideoOptions parse_video_options(const std::vector<std::string>& args) {
  VideoOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw VideoUsageError(arg + " needs a value");
      return args[++i];
    };
    if (arg == "--help" || arg == "-h") {
      o.help = true;
    } else if (arg == "--config") {
      o.config_path = value();
    } else if (arg == "--out") {
      o.mp4 = value();
    } else if (arg == "--poster") {
      o.poster = value();
    } else if (arg == "--ffmpeg") {
      o.ffmpeg = value();
    } else if (arg == "--fps") {
      o.fps = parse_int(arg, value(), 1, 120);
    } else if (arg == "--size") {
      const std::string& text = value();
      const auto x = text.find('x');
      if (x == std::string::npos) throw VideoUsageError("--size: expected WxH, got '" + text + "'");
      // Even sizes: H.264 in yuv420p halves both.
      o.width = parse_int(arg, text.substr(0, x), 16, 3840);
      o.height = parse_int(arg, text.substr(x + 1), 16, 2160);
      if (o.width % 2 != 0 || o.height % 2 != 0)
        throw VideoUsageError("--size: width and height must be even, got '" + text + "'");
    } else if (!arg.empty() && arg[0] == '-') {
      throw VideoUsageError("unknown option '" + arg + "'");
    } else if (o.directory.empty()) {
      o.directory = arg;
    } else {
      throw VideoUsageError("one DIR only ('" + o.directory + "', then '" + arg + "')");
    }
  }
  if (o.help) return o;
  if (o.config_path.empty()) throw VideoUsageError("--config FILE is required");
  if (o.directory.empty()) throw VideoUsageError("the session's DIR is required");
  if (o.mp4.empty()) o.mp4 = o.directory + "/demo.mp4";
  if (o.poster.empty()) o.poster = o.directory + "/demo.png";
  return o;
}

int run_video(const VideoOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto began = Clock::now();
  std::optional<MujocoRobot> robot;
  std::optional<RecordedSession> session;
  SimConfig config;
  try {
    config = load_sim_config(o.config_path);
    // Mesh warnings were the simulator's to give; the video shows what it simulated.
    robot.emplace(load_sim_scene(config, sim_terrain(config), [](const std::string&) {}));
    session.emplace(o.directory, *robot, config.robot.feet);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-video: %s\n", e.what());
    return kVideoFailed;
  }
  std::optional<OffscreenRenderer> renderer;
  std::optional<FfmpegPipe> encoder;
  try {
    renderer.emplace(*robot->model, o.width, o.height, config.robot.feet);
    encoder.emplace(o.ffmpeg, o.mp4, o.width, o.height, o.fps);
  } catch (const std::exception& e) {  // RenderError, EncoderUnavailable
    std::fprintf(stderr, "quadmpc-video: no video: %s\n", e.what());
    return kVideoUnavailable;
  }
  RenderView view;
  view.width = o.width;
  view.height = o.height;
  view.distance = 1.8;
  view.elevation = -18.0;
  const long frames =
      static_cast<long>(std::floor((session->end() - session->start()) * o.fps + 1e-9)) + 1;
  const long poster_frame = std::lround((session->poster_time() - session->start()) * o.fps);
  try {
    for (long k = 0; k < frames; ++k) {
      const double t = session->start() + static_cast<double>(k) / o.fps;
      const RgbImage image =
          renderer->render(session->state_at(t), view, format_caption(session->caption_at(t)));
      encoder->write(image);
      if (k == std::clamp(poster_frame, 0L, frames - 1)) write_png(o.poster, image);
    }
    encoder->finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-video: %s\n", e.what());
    return kVideoFailed;
  }
  const double took = std::chrono::duration<double>(Clock::now() - began).count();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(o.mp4, ec);
  std::fprintf(stderr,
               "quadmpc-video: %s: %ld frames, %.1f s at %d fps, %dx%d, %.1f MB, rendered in "
               "%.1f s (%.0f ms a frame); poster %s\n",
               o.mp4.c_str(), frames, static_cast<double>(frames) / o.fps, o.fps, o.width, o.height,
               static_cast<double>(ec ? 0 : bytes) / 1e6, took,
               1e3 * took / static_cast<double>(frames), o.poster.c_str());
  return 0;
}

}  // namespace quadmpc::sim
