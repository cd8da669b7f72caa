#include "quadmpc/sim/view_controls.hpp"

#include <algorithm>
#include <cmath>

namespace quadmpc::sim {
namespace {
constexpr double kDegreesPerPixel = 0.3;
constexpr double kPanPerPixel = 0.0015;  // of the camera's distance
constexpr double kZoomPerStep = 0.9;
constexpr double kPi = 3.14159265358979323846;

CameraAim starting_aim() {
  CameraAim aim;
  aim.distance = 1.8;
  aim.azimuth = 135.0;
  aim.elevation = -20.0;
  return aim;
}
}  // namespace

ViewControls::ViewControls() : aim_(starting_aim()) {}

void ViewControls::press(ViewKey key) {
  switch (key) {
    case ViewKey::kPause:
      paused_ = !paused_;
      break;
    case ViewKey::kFollow:
      following_ = !following_;
      break;
    case ViewKey::kReset: {
      const Eigen::Vector3d lookat = aim_.lookat;
      aim_ = starting_aim();
      aim_.lookat = lookat;
      following_ = true;
      break;
    }
  }
}

void ViewControls::orbit(double dx, double dy) {
  aim_.azimuth = std::fmod(aim_.azimuth - dx * kDegreesPerPixel, 360.0);
  aim_.elevation = std::clamp(aim_.elevation - dy * kDegreesPerPixel, -89.0, 89.0);
}

void ViewControls::pan(double dx, double dy) {
  // In the ground plane: dragging right moves the scene right, dragging down pulls it closer.
  const double azimuth = aim_.azimuth * kPi / 180.0;
  const Eigen::Vector3d forward(std::cos(azimuth), std::sin(azimuth), 0.0);
  const Eigen::Vector3d right(std::sin(azimuth), -std::cos(azimuth), 0.0);
  const double scale = kPanPerPixel * aim_.distance;
  aim_.lookat += (-dx * right + dy * forward) * scale;
  following_ = false;
}

void ViewControls::zoom(double steps) {
  aim_.distance =
      std::clamp(aim_.distance * std::pow(kZoomPerStep, steps), kMinDistance, kMaxDistance);
}

void ViewControls::track(const Eigen::Vector3d& trunk) {
  if (following_) aim_.lookat = trunk;
}

}  // namespace quadmpc::sim
