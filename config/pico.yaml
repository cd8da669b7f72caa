# pico: written by quadmpc-setup from robots/pico/robot.urdf.
# 2.50 kg, legs 0.325 m (thigh 0.164 + shank 0.160), standing 0.226 m high; DM-J4310 motors.
# Size-dependent values are scaled from config/q12.yaml (12.72 kg, 0.426 m legs) by dynamic similarity: lengths x0.762, times x0.873, torques x0.150.
# Check `quadmpcd --config THIS --check`; key reference: config/examples/.
# FILL IN before the robot moves: each motor's can_id, master_id, sign and zero_offset,
# and each bus's spec (the SocketCAN interface). The values below are placeholders.

# One bus per leg; 3 motors x (command + feedback) at 1 kHz is ~81 % of 1 Mbit/s at
# worst-case bit stuffing, so the load limit is 85 % (real frames stuff far less).
buses:
  - name: FL
    spec: can0         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: FR
    spec: can1         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: HL
    spec: can2         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85
  - name: HR
    spec: can3         # PLACEHOLDER: the leg's CAN interface
    bitrate: 1000000
    load_limit: 0.85

# DM-J4310 (DaMiao): the lightest catalogued motor with >= 4.4 N m peak (6 x the largest standing torque, 0.74 N m: the URDF's efforts are placeholders) and >= 11.5 rad/s (a swing's joint speed scaled to the leg length).
motors:
  - joint: FL_HAA
    bus: FL
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: FL_HFE
    bus: FL
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: FL_KFE
    bus: FL
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: FR_HAA
    bus: FR
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: FR_HFE
    bus: FR
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: FR_KFE
    bus: FR
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HL_HAA
    bus: HL
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HL_HFE
    bus: HL
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HL_KFE
    bus: HL
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HR_HAA
    bus: HR
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HR_HFE
    bus: HR
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: HR_KFE
    bus: HR
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J4310
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0

# The robot's description, for quadmpcd and the simulator (tools/sim/README.md).
robot:
  urdf: robots/pico/robot.urdf    # relative to this file
  imu_link: base_link
  feet: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT] # front-left, front-right, hind-left, hind-right
  armature: 0.0018                # kg m^2 reflected rotor inertia (DM-J4310)
  foot_radius: 0.01525            # m: a standing foot frame is this high
#   The URDF names its meshes package://...; list the folders that hold the packages
#   (relative to this file) so the simulator can use them:
  # mesh_search_path: [../share]
  # Feet under the hips, knees back, by inverse kinematics (quadmpc-setup).
  standing_pose:
    base_position: [0.0, 0.0, 0.2262]
    base_orientation_xyzw: [0.0, 0.0, 0.0, 1.0]
    joints:
      FL_HAA: 0.0000
      FL_HFE: 0.8510
      FL_KFE: -1.7020
      FR_HAA: 0.0000
      FR_HFE: 0.8510
      FR_KFE: -1.7020
      HL_HAA: 0.0000
      HL_HFE: 0.8510
      HL_KFE: -1.7020
      HR_HAA: 0.0000
      HR_HFE: 0.8510
      HR_KFE: -1.7020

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
  impedance_kp: 2.995             # N m/rad, joint_impedance only
  impedance_kd: 0.06534           # N m s/rad
  hold_kp: 2.995                  # the drivers' PD if commands stop a while
  hold_kd: 0.06534
  torque_limit: 7                 # N m, from DM-J4310 peak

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
  pd_kp: 37.43                    # N m/rad, stand-up / sit-down joint PD
  pd_kd: 0.3921                   # N m s/rad
  damping_kd: 0.2614              # DAMPING: kp = 0, kd > 0
  shutdown_damping_s: 0.3
#   The URDF gives these joints no real position limits (continuous, or a placeholder
#   such as +-10 rad): measure the hard stops and set them here.
  # joint_limits:
  #   FL_HAA: [-1.0000, 1.0000]
  #   FL_HFE: [-0.1490, 2.2616]
  #   FL_KFE: [-3.5233, -0.7020]
  #   FR_HAA: [-1.0000, 1.0000]
  #   FR_HFE: [-0.1490, 2.2616]
  #   FR_KFE: [-3.5233, -0.7020]
  #   HL_HAA: [-1.0000, 1.0000]
  #   HL_HFE: [-0.1490, 2.2616]
  #   HL_KFE: [-3.5233, -0.7020]
  #   HR_HAA: [-1.0000, 1.0000]
  #   HR_HFE: [-0.1490, 2.2616]
  #   HR_KFE: [-3.5233, -0.7020]
  sitting_pose:               # rad, folded with the feet under the hips
    FL_HAA: 0.0000
    FL_HFE: 1.2616
    FL_KFE: -2.5233
    FR_HAA: 0.0000
    FR_HFE: 1.2616
    FR_KFE: -2.5233
    HL_HAA: 0.0000
    HL_HFE: 1.2616
    HL_KFE: -2.5233
    HR_HAA: 0.0000
    HR_HFE: 1.2616
    HR_KFE: -2.5233

commands:
  max_forward_speed: 0.8728       # m/s
  max_lateral_speed: 0.4364       # m/s
  max_yaw_rate: 1.719             # rad/s
  min_step_period: 0.1746         # s
  max_step_period: 0.8728
  min_duty_factor: 0.2
  max_duty_factor: 1.0
  min_step_height: 0.0
  max_step_height: 0.1143         # m
  min_body_height: 0.1199         # m
  max_body_height: 0.3167         # m, within the legs' reach
  velocity_timeout_s: 0.5
  velocity_decay_s: 0.2

gaits:
  default: trot
  step_period: 0.5                # s, one full cycle; TUNED (quadmpc-setup wrote 0.4364): config/robots/pico/README.md
  duty_factor: 0.6
  step_height: 0.08381            # m
  body_height: 0.2262             # m, the standing pose's
  capture_gain: -1                # s; negative: sqrt(h/g)
  max_step: 0.1524                # m, longest step from under the hip

estimator:
  contact_force_ratio: 0.48       # of m g / 4: a stance foot's confirmed load
  accel_noise: 0.5                # m/s^2
  foot_stance_noise: 0.001524     # m/sqrt(s)
  foot_swing_noise: 10.0          # m/sqrt(s)
  foot_position_noise: 0.003809   # m
  foot_velocity_noise: 0.04364    # m/s
  foot_height_noise: 0.003809     # m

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
    base_position: 172.3
    base_orientation: 100.0
    base_linear_velocity: 13.13
    base_angular_velocity: 7.618
    joint_position: 1.0
    joint_velocity: 0.07618
    torque: 0.04461
    contact_force: 0.2589
    swing_foot: 1723
    friction_cone: 258.9
    terminal_scale: 10.0
