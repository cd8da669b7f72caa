#pragma once
// A virtual X display for the live view's tests: Xvfb on a display number it picks itself, and a
// client that does what a user and a window manager would: find the simulator's window, take a
// screenshot of it, press a key in it, and click its close button (the WM_DELETE_WINDOW message
// a window manager sends for that button).
#include <X11/Xlib.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace quadmpc::sim::test {

class XvfbServer {
 public:
  // Starts Xvfb and waits until it accepts clients. Throws std::runtime_error when Xvfb is not
  // installed or does not start.
  XvfbServer(int width, int height);
  ~XvfbServer();
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  const std::string& display() const { return display_; }  // ":N"

 private:
  pid_t pid_ = -1;
  std::string display_;
};

struct Screenshot {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // rows top to bottom

  // Pixels of the robot's orange (robot_scene.hpp's collision shapes, lit).
  long orange_pixels() const;
  // Pixels that differ from `other`'s by more than `threshold` in some channel, in rows
  // [top, bottom) only (the caption and the key help at the edges left out).
  long differing_pixels(const Screenshot& other, int top, int bottom, int threshold = 24) const;
};

class X11Client {
 public:
  explicit X11Client(const std::string& display);  // throws std::runtime_error
  ~X11Client();
  X11Client(const X11Client&) = delete;
  X11Client& operator=(const X11Client&) = delete;

  // The top-level window with this title, once it is mapped.
  std::optional<Window> find_window(const std::string& title, std::chrono::milliseconds timeout);
  bool window_exists(const std::string& title);
  Screenshot grab(Window window);
  void press_key(Window window, unsigned long keysym);
  // What a window manager does when the user clicks the window's close button.
  void click_close_button(Window window);

 private:
  Display* display_ = nullptr;
};

}  // namespace quadmpc::sim::test
