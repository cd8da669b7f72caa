#include "x11_display.hpp"

#include <X11/Xatom.h>
#include <X11/Xutil.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace quadmpc::sim::test {
namespace {

std::optional<Window> find_titled(Display* display, Window parent, const std::string& title) {
  Window root = 0, up = 0;
  Window* children = nullptr;
  unsigned int count = 0;
  if (XQueryTree(display, parent, &root, &up, &children, &count) == 0) return std::nullopt;
  std::optional<Window> found;
  for (unsigned int i = 0; i < count && !found; ++i) {
    char* name = nullptr;
    if (XFetchName(display, children[i], &name) != 0 && name != nullptr) {
      XWindowAttributes attributes;
      if (title == name && XGetWindowAttributes(display, children[i], &attributes) != 0 &&
          attributes.map_state == IsViewable) {
        found = children[i];
      }
      XFree(name);
    }
    if (!found) found = find_titled(display, children[i], title);
  }
  if (children != nullptr) XFree(children);
  return found;
}

}  // namespace

XvfbServer::XvfbServer(int width, int height) {
  // -displayfd: Xvfb takes the first free display number and writes it to this pipe once it
  // accepts clients.
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const std::string fd = std::to_string(fds[1]);
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  std::vector<std::string> argv{"Xvfb", "-displayfd", fd,          "-screen",
                                "0",    screen,       "-nolisten", "tcp"};
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const int failed = posix_spawnp(&pid_, "Xvfb", nullptr, nullptr, args.data(), environ);
  close(fds[1]);
  if (failed != 0) {
    close(fds[0]);
    pid_ = -1;
    throw std::runtime_error("cannot start Xvfb (Debian: xvfb)");
  }
  std::string number;
  pollfd p{fds[0], POLLIN, 0};
  while (poll(&p, 1, 10000) > 0) {
    char c = 0;
    if (read(fds[0], &c, 1) != 1 || c == '\n') break;
    number += c;
  }
  close(fds[0]);
  if (number.empty()) throw std::runtime_error("Xvfb did not report a display within 10 s");
  display_ = ":" + number;
}

XvfbServer::~XvfbServer() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }
}

long Screenshot::orange_pixels() const {
  long n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int r = rgb[i], g = rgb[i + 1], b = rgb[i + 2];
    if (r > 120 && r - b > 90 && r - g > 30 && g - b > 20) ++n;
  }
  return n;
}

long Screenshot::differing_pixels(const Screenshot& other, int top, int bottom,
                                  int threshold) const {
  if (other.width != width || other.height != height) return static_cast<long>(width) * height;
  long n = 0;
  for (int y = std::max(top, 0); y < std::min(bottom, height); ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
      for (int c = 0; c < 3; ++c) {
        if (std::abs(int{rgb[i + c]} - int{other.rgb[i + c]}) > threshold) {
          ++n;
          break;
        }
      }
    }
  }
  return n;
}

X11Client::X11Client(const std::string& display) : display_(XOpenDisplay(display.c_str())) {
  if (display_ == nullptr) throw std::runtime_error("cannot open X display " + display);
}

X11Client::~X11Client() {
  XCloseDisplay(display_);
}

std::optional<Window> X11Client::find_window(const std::string& title,
                                             std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (auto w = find_titled(display_, DefaultRootWindow(display_), title)) return w;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

bool X11Client::window_exists(const std::string& title) {
  return find_titled(display_, DefaultRootWindow(display_), title).has_value();
}

Screenshot X11Client::grab(Window window) {
  XWindowAttributes attributes;
  if (XGetWindowAttributes(display_, window, &attributes) == 0)
    throw std::runtime_error("the window is gone");
  XImage* image = XGetImage(display_, window, 0, 0, static_cast<unsigned>(attributes.width),
                            static_cast<unsigned>(attributes.height), AllPlanes, ZPixmap);
  if (image == nullptr) throw std::runtime_error("XGetImage failed");
  Screenshot shot;
  shot.width = image->width;
  shot.height = image->height;
  shot.rgb.resize(static_cast<std::size_t>(shot.width) * shot.height * 3);
  for (int y = 0; y < shot.height; ++y) {
    for (int x = 0; x < shot.width; ++x) {
      const unsigned long pixel = XGetPixel(image, x, y);  // 24-bit TrueColor: 0xRRGGBB
      std::uint8_t* out = shot.rgb.data() + (static_cast<std::size_t>(y) * shot.width + x) * 3;
      out[0] = static_cast<std::uint8_t>((pixel & image->red_mask) >> 16);
      out[1] = static_cast<std::uint8_t>((pixel & image->green_mask) >> 8);
      out[2] = static_cast<std::uint8_t>(pixel & image->blue_mask);
    }
  }
  XDestroyImage(image);
  return shot;
}

void X11Client::press_key(Window window, unsigned long keysym) {
  for (const int type : {KeyPress, KeyRelease}) {
    XKeyEvent key{};
    key.type = type;
    key.display = display_;
    key.window = window;
    key.root = DefaultRootWindow(display_);
    key.subwindow = None;
    key.time = CurrentTime;
    key.same_screen = True;
    key.keycode = XKeysymToKeycode(display_, keysym);
    XSendEvent(display_, window, True, type == KeyPress ? KeyPressMask : KeyReleaseMask,
               reinterpret_cast<XEvent*>(&key));
  }
  XFlush(display_);
}

void X11Client::click_close_button(Window window) {
  XEvent event{};
  event.xclient.type = ClientMessage;
  event.xclient.window = window;
  event.xclient.message_type = XInternAtom(display_, "WM_PROTOCOLS", False);
  event.xclient.format = 32;
  event.xclient.data.l[0] = static_cast<long>(XInternAtom(display_, "WM_DELETE_WINDOW", False));
  event.xclient.data.l[1] = CurrentTime;
  XSendEvent(display_, window, False, NoEventMask, &event);
  XFlush(display_);
}

}  // namespace quadmpc::sim::test
