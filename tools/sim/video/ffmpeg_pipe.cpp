#include "ffmpeg_pipe.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

extern char** environ;

namespace quadmpc::sim {

FfmpegPipe::FfmpegPipe(const std::string& ffmpeg, const std::string& mp4, int width, int height,
                       int fps)
    : mp4_(mp4), width_(width), height_(height) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
  // yuv420p for players that know only that; faststart: the index first, so a browser plays the
  // file while it downloads.
  std::vector<std::string> argv{ffmpeg,      "-loglevel",
                                "error",     "-y",
                                "-f",        "rawvideo",
                                "-pix_fmt",  "rgb24",
                                "-s",        std::to_string(width) + "x" + std::to_string(height),
                                "-r",        std::to_string(fps),
                                "-i",        "pipe:0",
                                "-c:v",      "libx264",
                                "-preset",   "veryfast",
                                "-crf",      "23",
                                "-pix_fmt",  "yuv420p",
                                "-movflags", "+faststart",
                                mp4};
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  const int failed = posix_spawnp(&pid_, ffmpeg.c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (failed != 0) {
    close(fds[1]);
    pid_ = -1;
    throw EncoderUnavailable("cannot start " + ffmpeg + ": " + std::strerror(failed) +
                             " (Debian: apt-get install ffmpeg)");
  }
  stdin_ = fds[1];
}

FfmpegPipe::~FfmpegPipe() {
  if (stdin_ >= 0) close(stdin_);
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    std::remove(mp4_.c_str());
  }
}

void FfmpegPipe::write(const RgbImage& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw std::runtime_error("a frame of " + std::to_string(frame.width) + "x" +
                             std::to_string(frame.height) + " for a video of " +
                             std::to_string(width_) + "x" + std::to_string(height_));
  }
  const std::uint8_t* data = frame.pixels.data();
  std::size_t left = frame.pixels.size();
  while (left > 0) {
    const ssize_t n = ::write(stdin_, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("ffmpeg stopped taking frames (see its message above)");
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

void FfmpegPipe::finish() {
  close(stdin_);
  stdin_ = -1;
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(mp4_.c_str());
    throw std::runtime_error("ffmpeg failed writing " + mp4_ + " (see its message above)");
  }
}

}  // namespace quadmpc::sim
