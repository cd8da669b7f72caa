# lynx: written by quadmpc-setup from robots/lynx/robot.urdf.
# 13.00 kg, legs 0.400 m (thigh 0.200 + shank 0.200), standing 0.280 m high; DM-J8009 motors.
# Size-dependent values are scaled from config/q12.yaml (12.72 kg, 0.426 m legs) by dynamic similarity: lengths x0.939, times x0.969, torques x0.960.
# Check `quadmpcd --config THIS --check`; key reference: config/examples/.
# FILL IN before the robot moves: each motor's can_id, master_id, sign and zero_offset,
# and each bus's spec (the SocketCAN interface). The values below are placeholders.

# One bus per leg; 3 motors x (command + feedback) at 1 kHz is ~81 % of 1 Mbit/s at
# worst-case bit stuffing, so the load limit is 85 % (real frames stuff far less).
buses:
  - name: LF
    spec: can0         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: RF
    spec: can1         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: LH
    spec: can2         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: RH
    spec: can3         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85

# DM-J8009 (DaMiao): the lightest catalogued motor with >= 35.5 N m peak (the URDF's largest <limit effort>) and >= 10.0 rad/s (half the URDF's slowest <limit velocity>, at most 10 rad/s).
motors:
  - joint: LF_hip_roll_joint
    bus: LF
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LF_hip_pitch_joint
    bus: LF
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LF_knee_joint
    bus: LF
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_hip_roll_joint
    bus: RF
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_hip_pitch_joint
    bus: RF
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_knee_joint
    bus: RF
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_hip_roll_joint
    bus: LH
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_hip_pitch_joint
    bus: LH
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_knee_joint
    bus: LH
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_hip_roll_joint
    bus: RH
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_hip_pitch_joint
    bus: RH
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_knee_joint
    bus: RH
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J8009
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0

# The robot's description, for quadmpcd and the simulator (tools/sim/README.md).
robot:
  urdf: robots/lynx/robot.urdf    # relative to this file
  imu_link: imu_link
  feet: [LF_foot, RF_foot, LH_foot, RH_foot] # front-left, front-right, hind-left, hind-right
  armature: 0.0158                # kg m^2 reflected rotor inertia (DM-J8009)
  foot_radius: 0.02               # m: a standing foot frame is this high
  # Feet under the hips, knees back, by inverse kinematics (quadmpc-setup).
  standing_pose:
    base_position: [0.0, 0.0, 0.2800]
    base_orientation_xyzw: [0.0, 0.0, 0.0, 1.0]
    joints:
      LF_hip_roll_joint: 0.0000
      LF_hip_pitch_joint: -0.8632
      LF_knee_joint: 1.7264
      RF_hip_roll_joint: 0.0000
      RF_hip_pitch_joint: -0.8632
      RF_knee_joint: 1.7264
      LH_hip_roll_joint: 0.0000
      LH_hip_pitch_joint: -0.8632
      LH_knee_joint: 1.7264
      RH_hip_roll_joint: 0.0000
      RH_hip_pitch_joint: -0.8632
      RH_knee_joint: 1.7264

# quadmpc-sim: the MuJoCo simulator standing in for the robot (tools/sim/README.md).
simulator:
  timestep: 0.001
  friction: 0.8
  initial_height_offset: 0.0
  ground_truth_rate_hz: 500
  imu:
    rate_hz: 1000
    gyro_noise: 0.002
    accel_noise: 0.02
    orientation_noise: 0.001
    gyro_bias: [0.001, -0.0005, 0.0008]
    accel_bias: [0.02, -0.01, 0.03]
    seed: 1
  motors:
    pd_rate_hz: 10000
    can_timeout_s: 0.1
    torque_limit: 0
    ambient_c: 25

# ---- quadmpcd (daemon/README.md; config/examples/quadmpcd-commented.yaml).
control:
  mode: torque
  rate_hz: 1000
  impedance_kp: 19.19             # N m/rad, joint_impedance only
  impedance_kd: 0.4649            # N m s/rad
  hold_kp: 19.19                  # the drivers' PD if commands stop a while
  hold_kd: 0.4649
  torque_limit: 23.7              # N m, from the URDF's effort limit of LF_hip_roll_joint

imu:
  source: dds
  topic: rt/imu
  timeout_s: 0.05

safety:
  motor_timeout_s: 0.005
  max_temperature_c: 80.0
  joint_limit_margin: 0.15        # rad beyond the URDF limits still tolerated
  max_tilt_rad: 0.8
  max_policy_age_s: 0.05
  stand_up_duration_s: 2.0
  sit_down_duration_s: 2.0
  pd_kp: 239.9                    # N m/rad, stand-up / sit-down joint PD
  pd_kd: 2.79                     # N m s/rad
  damping_kd: 1.86                # DAMPING: kp = 0, kd > 0
  shutdown_damping_s: 0.3
  sitting_pose:               # rad, folded with the feet under the hips
    LF_hip_roll_joint: 0.0000
    LF_hip_pitch_joint: -1.2661
    LF_knee_joint: 2.5322
    RF_hip_roll_joint: 0.0000
    RF_hip_pitch_joint: -1.2661
    RF_knee_joint: 2.5322
    LH_hip_roll_joint: 0.0000
    LH_hip_pitch_joint: -1.2661
    LH_knee_joint: 2.5322
    RH_hip_roll_joint: 0.0000
    RH_hip_pitch_joint: -1.2661
    RH_knee_joint: 2.5322

commands:
  max_forward_speed: 0.969        # m/s
  max_lateral_speed: 0.4845       # m/s
  max_yaw_rate: 1.548             # rad/s
  min_step_period: 0.1938         # s
  max_step_period: 0.969
  min_duty_factor: 0.2
  max_duty_factor: 1.0
  min_step_height: 0.0
  max_step_height: 0.1408         # m
  min_body_height: 0.1484         # m
  max_body_height: 0.392          # m, within the legs' reach
  velocity_timeout_s: 0.5
  velocity_decay_s: 0.2

gaits:
  default: trot
  step_period: 0.6                # s, one full cycle; TUNED (quadmpc-setup wrote 0.4845): config/robots/lynx/README.md
  duty_factor: 0.6
  step_height: 0.1033             # m
  body_height: 0.2800             # m, the standing pose's
  capture_gain: -1                # s; negative: sqrt(h/g)
  max_step: 0.1878                # m, longest step from under the hip
  # The walk's top speed: lynx's tuned 0.6 s step period makes its walk cycle 1.2 s, and at the
  # derived 0.45 x max_forward_speed (0.44 m/s) the stride outgrew the legs and it fell; 0.35
  # walks within 3 % (tools/gait-table).
  walk: { max_speed: 0.35 }

estimator:
  contact_force_ratio: 0.48       # of m g / 4: a stance foot's confirmed load
  accel_noise: 0.5                # m/s^2
  foot_stance_noise: 0.001878     # m/sqrt(s)
  foot_swing_noise: 10.0          # m/sqrt(s)
  foot_position_noise: 0.004695   # m
  foot_velocity_noise: 0.04845    # m/s
  foot_height_noise: 0.004695     # m

threads:
  control: { priority: 80, cpu: 1 }
  io: { priority: 40, cpu: 0 }
  solver: { priority: 60, cpu: 1 }
  lock_memory: true

telemetry:
  joint_states_rate_hz: 200
  status_rate_hz: 20
  odometry_rate_hz: 100
  dds_domain: -1

# The whole-body MPC. Weights keep each term's share of the cost at this robot's scale.
solver:
  knots: 50                       # 0.50 s, at least one gait cycle
  dt: 0.01
  iterations: 1
  threads: 1
  rate_hz: 100
  max_duty_cycle: 0.8
  friction_coefficient: 0.7
  weights:
    base_position: 113.4
    base_orientation: 100.0
    base_linear_velocity: 10.65
    base_angular_velocity: 9.39
    joint_position: 1.0
    joint_velocity: 0.0939
    torque: 0.001086
    contact_force: 0.009574
    swing_foot: 1134
    friction_cone: 9.574
    terminal_scale: 10.0
