#pragma once
// Offscreen pictures of the simulation, written as PNG: MuJoCo's renderer in an EGL context
// without any window or display (Mesa's surfaceless platform, software rendering), so it works
// on a headless machine. What the pictures show is robot_scene.hpp's.
//
// Built only where EGL and libpng were found (QUADMPC_SIM_HAVE_RENDER); elsewhere, and where no
// EGL display can be opened, constructing a renderer throws RenderError.
#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/sim/robot_scene.hpp"

namespace quadmpc::sim {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RenderView {
  int width = 640;
  int height = 480;
  double distance = 1.4;     // m from the point looked at (the trunk)
  double azimuth = 135.0;    // deg about world z
  double elevation = -20.0;  // deg, negative looks down
};

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // rows top to bottom, 3 bytes per pixel
};

// Whether this build has offscreen rendering at all.
bool offscreen_rendering_built();

class OffscreenRenderer {
 public:
  // A GL context and buffers for images up to max_width x max_height, of the simulator's scene
  // `model` with the force arrows of `feet` (robot_scene.hpp). Throws RenderError.
  OffscreenRenderer(const mjModel& model, int max_width, int max_height,
                    const std::vector<std::string>& feet = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Renders data (a state of `model`'s structure) looking at body `target`.
  RgbImage render(const mjData& data, int target_body, const RenderView& view);
  // Renders a state with its arrows, looking at the trunk, with a caption line at the top.
  RgbImage render(const SceneState& state, const RenderView& view, const std::string& caption);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws std::runtime_error when the file cannot be written.
void write_png(const std::string& path, const RgbImage& image);

}  // namespace quadmpc::sim
