// The live view's camera and keys (view_controls.hpp) and the caption line, without a window.
#include <gtest/gtest.h>

#include "quadmpc/sim/caption.hpp"
#include "quadmpc/sim/view_controls.hpp"

namespace quadmpc::sim {
namespace {

TEST(ViewControls, FollowsTheTrunkUntilPannedAndResetFollowsAgain) {
  ViewControls controls;
  EXPECT_TRUE(controls.following());
  controls.track({1.0, 2.0, 0.3});
  EXPECT_EQ(controls.aim().lookat, Eigen::Vector3d(1.0, 2.0, 0.3));
  controls.pan(100.0, 0.0);
  EXPECT_FALSE(controls.following());
  const Eigen::Vector3d panned = controls.aim().lookat;
  EXPECT_GT((panned - Eigen::Vector3d(1.0, 2.0, 0.3)).norm(), 0.1);
  EXPECT_DOUBLE_EQ(panned.z(), 0.3);  // in the ground plane
  controls.track({5.0, 5.0, 0.3});
  EXPECT_EQ(controls.aim().lookat, panned);
  controls.press(ViewKey::kReset);
  EXPECT_TRUE(controls.following());
  controls.track({5.0, 5.0, 0.3});
  EXPECT_EQ(controls.aim().lookat, Eigen::Vector3d(5.0, 5.0, 0.3));
}

TEST(ViewControls, KeysTogglePauseAndFollow) {
  ViewControls controls;
  EXPECT_FALSE(controls.paused());
  controls.press(ViewKey::kPause);
  EXPECT_TRUE(controls.paused());
  controls.press(ViewKey::kPause);
  EXPECT_FALSE(controls.paused());
  controls.press(ViewKey::kFollow);
  EXPECT_FALSE(controls.following());
  controls.press(ViewKey::kFollow);
  EXPECT_TRUE(controls.following());
}

TEST(ViewControls, OrbitTurnsAndTiltsWithinLimitsAndZoomStaysInRange) {
  ViewControls controls;
  const CameraAim start = controls.aim();
  controls.orbit(100.0, 0.0);
  EXPECT_NEAR(controls.aim().azimuth, start.azimuth - 30.0, 1e-9);
  controls.orbit(0.0, 10000.0);
  EXPECT_DOUBLE_EQ(controls.aim().elevation, -89.0);
  controls.zoom(1.0);
  EXPECT_LT(controls.aim().distance, start.distance);
  controls.zoom(1000.0);
  EXPECT_DOUBLE_EQ(controls.aim().distance, ViewControls::kMinDistance);
  controls.zoom(-1000.0);
  EXPECT_DOUBLE_EQ(controls.aim().distance, ViewControls::kMaxDistance);
}

TEST(Caption, SaysPhaseCommandSpeedAndSolverRate) {
  CaptionFields f;
  f.t = 12.34;
  f.phase = "walk";
  f.command = Eigen::Vector3d(0.42, 0.0, -0.5);
  f.speed = 0.4;
  f.solver_rate_hz = 98.4;
  EXPECT_EQ(format_caption(f),
            "t 12.3 s   walk   cmd vx +0.42 vy +0.00 m/s  yaw -0.50 rad/s   speed +0.40 m/s   "
            "solver 98 Hz");
  EXPECT_EQ(format_caption(CaptionFields{}), "t 0.0 s   speed +0.00 m/s");
}

TEST(Caption, HeadingSpeedIsAlongTheTrunkTurnedIntoTheGround) {
  const Eigen::Quaterniond facing_y(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(heading_speed(facing_y, {0.0, 0.5, 0.0}), 0.5, 1e-12);
  EXPECT_NEAR(heading_speed(facing_y, {0.5, 0.0, 0.0}), 0.0, 1e-12);
  // Pitched nose-down by 30 degrees, still heading along x.
  const Eigen::Quaterniond pitched(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(heading_speed(pitched, {0.3, 0.0, 0.1}), 0.3, 1e-12);
}

}  // namespace
}  // namespace quadmpc::sim
