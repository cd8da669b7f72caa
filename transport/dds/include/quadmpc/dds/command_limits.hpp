#pragma once
// Bounds on what a command may ask for. The daemon fills this from its YAML config; the defaults
// suit a 12 kg quadruped and exist so tests and tools have something sane.
namespace quadmpc::dds {

struct CommandLimits {
  double max_forward_speed = 1.0;  // |vx|, m/s
  double max_lateral_speed = 0.5;  // |vy|, m/s
  double max_yaw_rate = 1.5;       // |yaw rate|, rad/s
  double min_step_period = 0.2;    // s
  double max_step_period = 1.0;    // s
  double min_duty_factor = 0.2;
  double max_duty_factor = 1.0;
  double min_step_height = 0.0;   // m
  double max_step_height = 0.15;  // m
  double min_body_height = 0.15;  // m
  double max_body_height = 0.40;  // m
  // A velocity command older than this decays to zero, so a dead sender stops the robot.
  double velocity_timeout_s = 0.5;
  // Length of the ramp to zero after the timeout (0: stop at once).
  double velocity_decay_s = 0.0;
  // How long a commanding participant keeps the right to command after its last gait or
  // velocity command (CommandLease); others are refused meanwhile. 0: no arbitration.
  double command_lease_s = 1.0;
};

}  // namespace quadmpc::dds
