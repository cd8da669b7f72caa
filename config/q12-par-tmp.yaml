# q12: a Go1-class 12-DoF quadruped with DaMiao DM-J8009 motors, one CAN bus per leg.
# Sections: buses: and motors: (schema: transport/can, see config/examples/motors-commented.yaml),
# robot: and simulator: (tools/sim/README.md); control:, imu:, safety:, commands:, gaits:,
# threads:, telemetry:, solver: are quadmpcd's (daemon/README.md, config/examples/quadmpcd-commented.yaml).

# Each bus carries 3 motors x (command + feedback) at 1 kHz: 81 % of 1 Mbit/s at worst-case
# bit stuffing (135 bit per frame), just over the default 80 % limit; real frames stuff far
# less, so these buses allow 85 %.
buses:
  - name: FL
    spec: can0
    bitrate: 1000000
    load_limit: 0.85
  - name: FR
    spec: can1
    bitrate: 1000000
    load_limit: 0.85
  - name: RL
    spec: can2
    bitrate: 1000000
    load_limit: 0.85
  - name: RR
    spec: can3
    bitrate: 1000000
    load_limit: 0.85

motors:
  - joint: FL_hip_joint
    bus: FL
    can_id: 0x01
    master_id: 0x11
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: FL_thigh_joint
    bus: FL
    can_id: 0x02
    master_id: 0x12
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: FL_calf_joint
    bus: FL
    can_id: 0x03
    master_id: 0x13
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: FR_hip_joint
    bus: FR
    can_id: 0x01
    master_id: 0x11
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: FR_thigh_joint
    bus: FR
    can_id: 0x02
    master_id: 0x12
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: FR_calf_joint
    bus: FR
    can_id: 0x03
    master_id: 0x13
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RL_hip_joint
    bus: RL
    can_id: 0x01
    master_id: 0x11
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RL_thigh_joint
    bus: RL
    can_id: 0x02
    master_id: 0x12
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RL_calf_joint
    bus: RL
    can_id: 0x03
    master_id: 0x13
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RR_hip_joint
    bus: RR
    can_id: 0x01
    master_id: 0x11
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RR_thigh_joint
    bus: RR
    can_id: 0x02
    master_id: 0x12
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0
  - joint: RR_calf_joint
    bus: RR
    can_id: 0x03
    master_id: 0x13
    model: DM-J8009
    sign: 1
    zero_offset: 0.0
    gear_ratio: 1.0

# The robot's description, for the simulator (tools/sim/README.md documents every key).
robot:
  urdf: robots/q12/robot.urdf  # relative to this file
  imu_link: imu_link
  feet: [FL_foot, FR_foot, RL_foot, RR_foot]
  armature: 0.01  # kg m^2 reflected rotor inertia per joint (robots/q12/README.md)
  foot_radius: 0.02  # m, the foot spheres' radius: a standing foot frame is this high
  # Feet on the ground under the thigh joints: 2 * 0.213 * cos(0.9) + 0.02 = 0.2848 m.
  standing_pose:
    base_position: [0.0, 0.0, 0.2848]
    base_orientation_xyzw: [0.0, 0.0, 0.0, 1.0]
    joints:
      FL_hip_joint: 0.0
      FL_thigh_joint: 0.9
      FL_calf_joint: -1.8
      FR_hip_joint: 0.0
      FR_thigh_joint: 0.9
      FR_calf_joint: -1.8
      RL_hip_joint: 0.0
      RL_thigh_joint: 0.9
      RL_calf_joint: -1.8
      RR_hip_joint: 0.0
      RR_thigh_joint: 0.9
      RR_calf_joint: -1.8

# quadmpc-sim: the MuJoCo simulator standing in for the robot (tools/sim/README.md).
simulator:
  timestep: 0.001  # s
  friction: 0.8    # ground sliding friction
  initial_height_offset: 0.0  # m above the standing pose at t = 0
  ground_truth_rate_hz: 500   # ground_truth.csv rows and rt/quadmpc/sim/ground_truth
  imu:
    rate_hz: 1000
    gyro_noise: 0.002         # rad/s (1 sigma, per sample)
    accel_noise: 0.02         # m/s^2
    orientation_noise: 0.001  # rad
    gyro_bias: [0.001, -0.0005, 0.0008]
    accel_bias: [0.02, -0.01, 0.03]
    seed: 1
  motors:
    pd_rate_hz: 10000   # the driver's internal PD loop
    can_timeout_s: 0.1  # a motor disables itself after this long without a command
    torque_limit: 0     # N m; 0: the model's MIT torque range
    ambient_c: 25

# ---- quadmpcd (daemon/README.md; config/examples/quadmpcd-commented.yaml documents every key).

# How the control thread drives the joints.
control:
  mode: torque          # torque (u_ff + K·δ as torque) or joint_impedance (q_des, dq_des, kp, kd, τ_ff)
  rate_hz: 1000         # control loop; also the bus-load check's cycle rate
  impedance_kp: 20.0    # N m/rad at the joint, joint_impedance only
  impedance_kd: 0.5     # N m s/rad, joint_impedance only
  hold_kp: 20.0         # torque only: the drivers' PD around the state each command came from,
  hold_kd: 0.5          # so they hold the joints if commands stop for a while (daemon/README.md)
  torque_limit: 20.0    # N m at the joint: |τ| allowed from the policy

# Where orientation, angular velocity and acceleration come from.
imu:
  source: dds           # sensor_msgs/Imu over DDS (the only source so far)
  topic: rt/imu
  timeout_s: 0.05       # no sample for this long: logged, and DAMPING (IMU timeout) while the MPC drives

# The safety machine (daemon/README.md, "Safety state machine").
safety:
  motor_timeout_s: 0.005      # no feedback from a motor for this long: DAMPING
  max_temperature_c: 80.0     # hotter of motor and driver
  # rad beyond the joint limits still tolerated. A leg folded under the resting trunk lies
  # up to ~0.07 rad past the URDF's calf limit (-2.818), and a stand-up must start from there.
  joint_limit_margin: 0.15
  max_tilt_rad: 0.8           # base z axis vs world z
  max_policy_age_s: 0.05      # a policy older than this while the MPC drives: DAMPING
  stand_up_duration_s: 2.0    # interpolated joint PD from the current pose to the standing pose
  sit_down_duration_s: 2.0
  # Stand-up / sit-down joint PD. Stiff, because without the MPC this PD alone holds the
  # 12 kg trunk: the base sags about 7 mm below the standing pose at 250 N m/rad.
  pd_kp: 250.0                # N m/rad (motor range 0..500)
  pd_kd: 3.0                  # N m s/rad (motor range 0..5)
  damping_kd: 2.0             # DAMPING: kp = 0, kd > 0
  shutdown_damping_s: 0.3     # SIGINT/SIGTERM: damp this long, then disable the motors
  # joint_limits: { FL_calf_joint: [-2.6, -0.9] }   # optional overrides of the URDF limits
  sitting_pose:               # rad; joints not listed sit at their standing angle
    FL_thigh_joint: 1.4
    FL_calf_joint: -2.6
    FR_thigh_joint: 1.4
    FR_calf_joint: -2.6
    RL_thigh_joint: 1.4
    RL_calf_joint: -2.6
    RR_thigh_joint: 1.4
    RR_calf_joint: -2.6

# Limits on what DDS commands may ask for (transport/dds CommandLimits).
commands:
  max_forward_speed: 1.0      # m/s
  max_lateral_speed: 0.5      # m/s
  max_yaw_rate: 1.5           # rad/s
  min_step_period: 0.2        # s
  max_step_period: 1.0
  min_duty_factor: 0.2
  max_duty_factor: 1.0
  min_step_height: 0.0        # m
  max_step_height: 0.15
  min_body_height: 0.15       # m
  max_body_height: 0.40
  velocity_timeout_s: 0.5     # a velocity command older than this decays to zero
  velocity_decay_s: 0.2       # over this long

# Gait defaults when a command leaves them open.
gaits:
  default: trot               # stand, trot, walk, pace, bound, pronk
  step_period: 0.5            # s, one full cycle
  duty_factor: 0.6
  step_height: 0.11           # m (0.385 h): blind steps need the lift (0.08 stubbed the feet on a 5.7 cm step)
  body_height: 0.285          # m, base above the ground (the standing pose's 0.2848)
  capture_gain: -1            # foothold capture-point gain k, s; negative: sqrt(h/g)
  max_step: 0.2               # m, longest step from under the hip

# The state estimator (config/examples/quadmpcd-commented.yaml). Left out, the noises scale with
# the leg length; these are the values q12 was tuned with.
estimator:
  contact_force_ratio: 0.48083395841747933  # of m*g/4: 15 N on q12's 12.72 kg
  accel_noise: 0.5            # m/s^2
  foot_stance_noise: 0.002    # m/sqrt(s)
  foot_swing_noise: 10.0      # m/sqrt(s)
  foot_position_noise: 0.005  # m
  foot_velocity_noise: 0.05   # m/s
  foot_height_noise: 0.005    # m

# Scheduling. priority: SCHED_FIFO 1..99 (0: normal); cpu: pin to this CPU (-1: any). Where the
# process may not use them (no CAP_SYS_NICE / RLIMIT_RTPRIO) it says so in the log and goes on.
threads:
  # The real-time pair shares CPU 1: the control thread preempts the solver for its ~50 us a
  # millisecond, and the solver (100 Hz, ~5 ms a solve) leaves the rest of the core idle. The
  # I/O thread carries the IMU, so it runs real-time too, on CPU 0 away from the solver:
  # starved by other work it once delayed IMU samples for ~1 s.
  control: { priority: 80, cpu: 1 }
  io: { priority: 40, cpu: 0 }
  solver: { priority: 60, cpu: -1 }
  lock_memory: true           # mlockall(MCL_CURRENT | MCL_FUTURE)

# Telemetry published by the I/O thread.
telemetry:
  joint_states_rate_hz: 200   # rt/joint_states
  status_rate_hz: 20          # rt/quadmpc/status
  odometry_rate_hz: 100       # rt/odom
  dds_domain: -1              # -1: ROS_DOMAIN_ID (default 0)

# The whole-body MPC (multibody FDDP). Not wired into quadmpcd yet: these are the values the
# solver thread will read.
solver:
  knots: 50                   # horizon knots (50 x 0.01 s = 0.5 s)
  dt: 0.01                    # s between knots
  iterations: 1               # FDDP iterations per solve
  threads: 2
  parallel_riccati: on
  rate_hz: 100                # solves per second on absolute deadlines (1..1000)
  max_duty_cycle: 0.8         # at most this share of its core: rests >= solve x 0.25
  friction_coefficient: 0.7
  weights:
    base_position: 100.0
    base_orientation: 100.0
    base_linear_velocity: 10.0
    base_angular_velocity: 10.0
    joint_position: 1.0
    joint_velocity: 0.1
    torque: 0.001
    contact_force: 0.01         # toward an equal share of the weight: keeps tangential forces (and foot creep) small
    swing_foot: 1000.0
    friction_cone: 10.0
    terminal_scale: 10.0       # terminal weights = running weights x this
