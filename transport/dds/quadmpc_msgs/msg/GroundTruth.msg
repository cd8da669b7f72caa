# The simulator's ground truth (quadmpc-sim only; tests and plots use it, never the daemon),
# published on /quadmpc/sim/ground_truth (best effort) at the simulator's ground-truth rate.

std_msgs/Header header                  # stamp: the start (CLOCK_MONOTONIC) + simulated time;
                                        # frame_id: the world frame
string child_frame_id                   # the base link
geometry_msgs/Pose pose                 # base pose in the world frame (orientation base -> world)
geometry_msgs/Vector3 linear_velocity   # base velocity in the world frame, m/s
geometry_msgs/Vector3 angular_velocity  # base angular velocity in the base frame, rad/s
string[] foot_names                     # the feet of the robot config, in its order
geometry_msgs/Vector3[] foot_forces     # the ground's force on each foot, world frame, N
