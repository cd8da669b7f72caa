// quadmpc-video: a finished demo session as an MP4 (usage: quadmpc-video --help).
#include <signal.h>

#include <cstdio>
#include <string>
#include <vector>

#include "video_program.hpp"

int main(int argc, char** argv) {
  using namespace quadmpc::sim;
  VideoOptions options;
  try {
    options = parse_video_options(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const VideoUsageError& e) {
    std::fprintf(stderr, "quadmpc-video: %s\n\n%s", e.what(), video_usage());
    return 2;
  }
  if (options.help) {
    std::fputs(video_usage(), stdout);
    return 0;
  }
  // A dead encoder shows as a failed write, not as a SIGPIPE that ends the program unexplained.
  signal(SIGPIPE, SIG_IGN);
  return run_video(options);
}
