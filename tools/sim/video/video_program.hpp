#pragma once
// quadmpc-video: the demo's video, rendered offscreen AFTER the session from what it recorded
// (recorded_session.hpp), so the rendering cannot disturb the real-time run: a camera following
// the trunk, robot_scene.hpp's picture, the caption line, 30 frames per simulated second.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace quadmpc::sim {

struct VideoOptions {
  std::string config_path;
  std::string directory;  // the session's recordings
  std::string mp4;        // default DIR/demo.mp4
  std::string poster;     // default DIR/demo.png
  std::string ffmpeg = "ffmpeg";
  int fps = 30;
  int width = 1280;
  int height = 720;
  bool help = false;
};

class VideoUsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws VideoUsageError with a one-line reason.
VideoOptions parse_video_options(const std::vector<std::string>& args);
const char* video_usage();

// Exit statuses of run_video beyond 0 (done).
inline constexpr int kVideoFailed = 1;       // unreadable config or recordings, a failed encoder
inline constexpr int kVideoUnavailable = 3;  // no ffmpeg, no OpenGL: the one-line reason said

// Renders and encodes; says what it made (or why not) on stderr. Returns the exit status.
int run_video(const VideoOptions& options);

}  // namespace quadmpc::sim
