#pragma once
// Keeps a flood of bad input from flooding the log: up to `burst` lines per window, then
// silence, with the number of lines held back reported on the first line of the next window.
// (A sender at 10 kHz of NaN commands would otherwise write 10 000 warnings a second and
// starve the disk and the terminal; the counters in rt/quadmpc/status still count every one.)
#include <cstdint>

namespace quadmpc::dds {

class LogRateLimiter {
 public:
  explicit LogRateLimiter(int burst = 10, std::int64_t window_ns = 1'000'000'000)
      : burst_(burst), window_ns_(window_ns) {}

  // Whether a line at `now_ns` may be written. When it may and lines were held back since the
  // last one written, `held_back` says how many (else 0).
  bool allow(std::int64_t now_ns, std::uint64_t& held_back) {
    held_back = 0;
    if (!started_ || now_ns - window_start_ns_ >= window_ns_) {
      started_ = true;
      window_start_ns_ = now_ns;
      written_ = 0;
    }
    if (written_ >= burst_) {
      ++held_;
      return false;
    }
    ++written_;
    held_back = held_;
    held_ = 0;
    return true;
  }

 private:
  int burst_;
  std::int64_t window_ns_;
  bool started_ = false;
  std::int64_t window_start_ns_ = 0;
  int written_ = 0;
  std::uint64_t held_ = 0;
};

}  // namespace quadmpc::dds
