#pragma once
// An H.264 MP4 written by ffmpeg (Debian's, with libx264), fed raw RGB frames through a pipe:
// the encoder runs in its own process, alongside the renderer.
#include <sys/types.h>

#include <stdexcept>
#include <string>

#include "quadmpc/sim/offscreen_renderer.hpp"

namespace quadmpc::sim {

class EncoderUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class FfmpegPipe {
 public:
  // Starts `ffmpeg` (a name looked up on PATH, or a path) writing `mp4`. Throws
  // EncoderUnavailable when it cannot be started.
  FfmpegPipe(const std::string& ffmpeg, const std::string& mp4, int width, int height, int fps);
  // Kills ffmpeg if finish() was not reached (the partial file is removed).
  ~FfmpegPipe();
  FfmpegPipe(const FfmpegPipe&) = delete;
  FfmpegPipe& operator=(const FfmpegPipe&) = delete;

  // Throws std::runtime_error when ffmpeg has stopped taking frames.
  void write(const RgbImage& frame);
  // Ends the stream and waits for ffmpeg; throws std::runtime_error when it failed.
  void finish();

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
  std::string mp4_;
  int width_, height_;
};

}  // namespace quadmpc::sim
