#pragma once
// The live view's camera and keys, apart from the window toolkit so that they can be tested:
//   left drag     orbit about the point looked at
//   right drag    pan (and stop following the robot)
//   scroll        zoom
//   space         pause the picture (the simulation runs on)
//   F             follow the robot (on at the start) or stay where the camera is
//   R             back to the starting camera, following
#include <Eigen/Core>

#include "quadmpc/sim/robot_scene.hpp"

namespace quadmpc::sim {

enum class ViewKey { kPause, kFollow, kReset };

class ViewControls {
 public:
  ViewControls();

  const CameraAim& aim() const { return aim_; }
  bool paused() const { return paused_; }
  bool following() const { return following_; }

  void press(ViewKey key);
  // A mouse move of (dx, dy) pixels with the left button (orbit) or the right one (pan).
  void orbit(double dx, double dy);
  void pan(double dx, double dy);
  // Scroll wheel steps: positive zooms in.
  void zoom(double steps);
  // Once per frame: where the trunk is now, which a following camera looks at.
  void track(const Eigen::Vector3d& trunk);

  static constexpr double kMinDistance = 0.3;  // m
  static constexpr double kMaxDistance = 20.0;

 private:
  CameraAim aim_;
  bool paused_ = false;
  bool following_ = true;
};

}  // namespace quadmpc::sim
