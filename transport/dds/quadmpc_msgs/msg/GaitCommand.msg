# What the robot should do: a mode of the safety state machine, a gait and its parameters, and
# a base velocity. Published on /quadmpc/gait_cmd (reliable, keep-last 1). The velocity counts
# as a fresh velocity command, exactly like one on /cmd_vel, and times out the same way.

uint8 MODE_PASSIVE=0
uint8 MODE_DAMPING=1
uint8 MODE_STAND_UP=2
uint8 MODE_STAND=3
uint8 MODE_LOCOMOTE=4
uint8 MODE_SIT_DOWN=5

uint8 GAIT_STAND=0
uint8 GAIT_TROT=1
uint8 GAIT_WALK=2
uint8 GAIT_PACE=3
uint8 GAIT_BOUND=4
uint8 GAIT_PRONK=5

# step_period, duty_factor, step_height and body_height: 0 asks for the robot's default.
std_msgs/Header header
uint8 mode
uint8 gait
float64 step_period   # s, one full gait cycle
float64 duty_factor   # fraction of the cycle a foot is on the ground
float64 step_height   # m, swing apex above the ground
float64 body_height   # m, base above the ground
geometry_msgs/Twist velocity  # base frame; linear.x, linear.y and angular.z are followed
