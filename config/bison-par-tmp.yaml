# bison: written by quadmpc-setup from robots/bison/robot.urdf.
# 45.00 kg, legs 0.647 m (thigh 0.316 + shank 0.330), standing 0.450 m high; DM-J10010 motors.
# Size-dependent values are scaled from config/q12.yaml (12.72 kg, 0.426 m legs) by dynamic similarity: lengths x1.518, times x1.232, torques x5.369.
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

# DM-J10010 (DaMiao): the lightest catalogued motor with >= 80.0 N m peak (the URDF's largest <limit effort>).
motors:
  - joint: LF_HAA
    bus: LF
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LF_HFE
    bus: LF
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LF_KFE
    bus: LF
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_HAA
    bus: RF
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_HFE
    bus: RF
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RF_KFE
    bus: RF
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_HAA
    bus: LH
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_HFE
    bus: LH
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: LH_KFE
    bus: LH
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_HAA
    bus: RH
    can_id: 0x01       # PLACEHOLDER
    master_id: 0x11    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_HFE
    bus: RH
    can_id: 0x02       # PLACEHOLDER
    master_id: 0x12    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0
  - joint: RH_KFE
    bus: RH
    can_id: 0x03       # PLACEHOLDER
    master_id: 0x13    # PLACEHOLDER
    model: DM-J10010
    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint
    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad
    gear_ratio: 1.0

# The robot's description, for quadmpcd and the simulator (tools/sim/README.md).
robot:
  urdf: robots/bison/robot.urdf   # relative to this file
  imu_link: imu_link
  feet: [LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT] # front-left, front-right, hind-left, hind-right
  armature: 0.055                 # kg m^2 reflected rotor inertia (DM-J10010)
  foot_radius: 0.03               # m: a standing foot frame is this high
  # Feet under the hips, knees front back, hind forward, by inverse kinematics (quadmpc-setup).
  standing_pose:
    base_position: [0.0, 0.0, 0.4503]
    base_orientation_xyzw: [0.0, 0.0, 0.0, 1.0]
    joints:
      LF_HAA: 0.0000
      LF_HFE: 0.8950
      LF_KFE: -1.6835
      RF_HAA: 0.0000
      RF_HFE: 0.8950
      RF_KFE: -1.6835
      LH_HAA: 0.0000
      LH_HFE: -0.8950
      LH_KFE: 1.6835
      RH_HAA: 0.0000
      RH_HFE: -0.8950
      RH_KFE: 1.6835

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
  impedance_kp: 107.4             # N m/rad, joint_impedance only
  impedance_kd: 3.308             # N m s/rad
  hold_kp: 107.4                  # the drivers' PD if commands stop a while
  hold_kd: 3.308
  torque_limit: 80                # N m, from the URDF's effort limit of LF_HAA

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
  pd_kp: 500                      # N m/rad, stand-up / sit-down joint PD
  pd_kd: 5                        # N m s/rad
  damping_kd: 5                   # DAMPING: kp = 0, kd > 0
  shutdown_damping_s: 0.3
  sitting_pose:               # rad, folded with the feet under the hips
    LF_HAA: 0.0000
    LF_HFE: 1.4092
    LF_KFE: -2.5227
    RF_HAA: 0.0000
    RF_HFE: 1.4092
    RF_KFE: -2.5227
    LH_HAA: 0.0000
    LH_HFE: -1.4092
    LH_KFE: 2.5227
    RH_HAA: 0.0000
    RH_HFE: -1.4092
    RH_KFE: 2.5227

commands:
  max_forward_speed: 1.232        # m/s
  max_lateral_speed: 0.616        # m/s
  max_yaw_rate: 1.218             # rad/s
  min_step_period: 0.2464         # s
  max_step_period: 1.232
  min_duty_factor: 0.2
  max_duty_factor: 1.0
  min_step_height: 0.0
  max_step_height: 0.2277         # m
  min_body_height: 0.2386         # m
  max_body_height: 0.6304         # m, within the legs' reach
  velocity_timeout_s: 0.5
  velocity_decay_s: 0.2

gaits:
  default: trot
  step_period: 0.45                # s, one full cycle; TUNED (quadmpc-setup wrote 0.616): config/robots/bison/README.md
  duty_factor: 0.6
  step_height: 0.1669             # m
  body_height: 0.4503             # m, the standing pose's
  capture_gain: -1                # s; negative: sqrt(h/g)
  max_step: 0.3036                # m, longest step from under the hip
  # No velocity trim: bison's estimated speed reads 20-25 % under the truth in the simulator
  # (daemon/README.md, known limits), and the trim, which closes the loop on the estimate, made
  # it trot 14-29 % too fast. Untrimmed it trots within 10 %.
  velocity_trim_gain: 0

estimator:
  contact_force_ratio: 0.48       # of m g / 4: a stance foot's confirmed load
  accel_noise: 0.5                # m/s^2
  foot_stance_noise: 0.003036     # m/sqrt(s)
  foot_swing_noise: 10.0          # m/sqrt(s)
  foot_position_noise: 0.007589   # m
  foot_velocity_noise: 0.0616     # m/s
  foot_height_noise: 0.007589     # m

threads:
  control: { priority: 80, cpu: 1 }
  io: { priority: 40, cpu: 0 }
  solver: { priority: 60, cpu: -1 }
  lock_memory: true

telemetry:
  joint_states_rate_hz: 200
  status_rate_hz: 20
  odometry_rate_hz: 100
  dds_domain: -1

# The whole-body MPC. Weights keep each term's share of the cost at this robot's scale.
solver:
  knots: 62                       # 0.62 s, at least one gait cycle
  dt: 0.01
  iterations: 1
  threads: 2
  parallel_riccati: auto
  rate_hz: 100
  max_duty_cycle: 0.8
  friction_coefficient: 0.7
  weights:
    base_position: 43.41
    base_orientation: 100.0
    base_linear_velocity: 6.589
    base_angular_velocity: 15.18
    joint_position: 1.0
    joint_velocity: 0.1518
    torque: 3.468e-05
    contact_force: 0.000799
    swing_foot: 434.1
    friction_cone: 0.799
    terminal_scale: 10.0
