#pragma once
// quadmpc-sim --view: a window (GLFW) showing the running simulation with MuJoCo's renderer
// (robot_scene.hpp: the robot, the floor, the feet's forces, the commanded velocity), a caption
// line (time, the daemon's mode, its command, the speed, the solver rate), mouse orbit, pan and
// zoom, and keys to pause the picture and to follow the robot (view_controls.hpp).
//
// The view never slows the simulation down:
// - the window has its own thread, scheduled SCHED_IDLE (below any normal thread, nice 19
//   included; the simulator's SCHED_FIFO is not inherited) before it creates anything, so the
//   GL driver's threads run that way too, and it draws at most options.rate_hz frames a second;
// - the physics loop hands over its state with offer(): a copy of a few hundred bytes at the
//   view's rate under a try-lock, so it never waits; while the view reads the last state, the
//   next one is simply skipped.
// Closing the window ends the view only: the simulated robot stays up for its controller.
#include <mujoco/mujoco.h>

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/sim/sim_dds.hpp"
#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {

// No display, no GLFW in this build, no OpenGL: the one-line reason.
class ViewUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Whether this build has the window at all (GLFW was found).
bool live_view_built();

struct LiveViewOptions {
  std::string title = "quadmpc-sim";
  int width = 1280;
  int height = 720;
  double rate_hz = 30.0;          // frames per second, at most
  std::vector<std::string> feet;  // GroundTruth::foot_forces' links, in order
  // Called on the view's thread once a frame (not while paused): what the controller reports.
  std::function<ControllerReport()> controller;
};

class LiveView {
 public:
  // Opens the window and starts its thread; returns once the window shows. Throws
  // ViewUnavailable.
  LiveView(const mjModel& model, LiveViewOptions options);
  // Closes the window (within one frame) and joins the thread.
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // From the physics loop after a step: never blocks, never allocates.
  void offer(const mjData& data, const GroundTruth& truth);
  // Whether the user closed the window.
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadmpc::sim
