# A complete quadmpcd config with every key of the daemon's sections explained. It is the
# q12 robot (config/q12.yaml) written out with all defaults visible; the tests load it, so it
# stays valid. Unknown keys are errors everywhere, so a typo never falls back to a default.
# Validation messages name the file, the key and the reason, e.g.
#   config/x.yaml: safety.pd_kp: 600 at joint FL_hip_joint is 600 at the motor, beyond its range 500
# Check a config without starting anything:  quadmpcd --config FILE --check

# The motor table: every key is explained in config/examples/motors-commented.yaml.
# quadmpcd also checks each bus against its load budget at control.rate_hz, that every
# actuated URDF joint has exactly one motor, and that every motor names a URDF joint.
buses:
  - {name: FL, spec: can0, bitrate: 1000000, load_limit: 0.85}
  - {name: FR, spec: can1, bitrate: 1000000, load_limit: 0.85}
  - {name: RL, spec: can2, bitrate: 1000000, load_limit: 0.85}
  - {name: RR, spec: can3, bitrate: 1000000, load_limit: 0.85}
motors:
  - {joint: FL_hip_joint, bus: FL, can_id: 0x01, master_id: 0x11, model: DM-J8009}
  - {joint: FL_thigh_joint, bus: FL, can_id: 0x02, master_id: 0x12, model: DM-J8009}
  - {joint: FL_calf_joint, bus: FL, can_id: 0x03, master_id: 0x13, model: DM-J8009}
  - {joint: FR_hip_joint, bus: FR, can_id: 0x01, master_id: 0x11, model: DM-J8009}
  - {joint: FR_thigh_joint, bus: FR, can_id: 0x02, master_id: 0x12, model: DM-J8009}
  - {joint: FR_calf_joint, bus: FR, can_id: 0x03, master_id: 0x13, model: DM-J8009}
  - {joint: RL_hip_joint, bus: RL, can_id: 0x01, master_id: 0x11, model: DM-J8009}
  - {joint: RL_thigh_joint, bus: RL, can_id: 0x02, master_id: 0x12, model: DM-J8009}
  - {joint: RL_calf_joint, bus: RL, can_id: 0x03, master_id: 0x13, model: DM-J8009}
  - {joint: RR_hip_joint, bus: RR, can_id: 0x01, master_id: 0x11, model: DM-J8009}
  - {joint: RR_thigh_joint, bus: RR, can_id: 0x02, master_id: 0x12, model: DM-J8009}
  - {joint: RR_calf_joint, bus: RR, can_id: 0x03, master_id: 0x13, model: DM-J8009}

# The robot (shared with quadmpc-sim, tools/sim/README.md).
robot:
  urdf: ../robots/q12/robot.urdf  # relative to this file; loaded with quadmpc::dynamics
  imu_link: imu_link              # the IMU's frame; must be a URDF frame
  feet: [FL_foot, FR_foot, RL_foot, RR_foot]  # URDF frames, in the order FL FR RL RR
  armature: 0.01                  # kg m^2 rotor inertia per joint: the simulator's and the MPC model's
  foot_radius: 0.02               # m, height of a standing foot's frame above the ground
  standing_pose:                  # the stand-up target; every actuated joint needs an angle
    base_position: [0.0, 0.0, 0.2848]   # m; z is the standing height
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

control:
  mode: torque          # torque: the policy's u = u_ff + K·δ goes out as τ_ff with kp = kd = 0
                        # (Riccati feedback in the daemon at 1 kHz). joint_impedance: q_des,
                        # dq_des from the policy's reference with impedance_kp/kd, plus τ_ff
  rate_hz: 1000         # 100..10000; the control thread's period and the bus-load cycle
  impedance_kp: 20.0    # N m/rad at the joint; required in joint_impedance (no default: it depends
  impedance_kd: 0.5     # on the robot), checked against the motor's kp/kd ranges; N m s/rad
  hold_kp: 20.0         # torque: each command also carries this PD around the joint state it
  hold_kd: 0.5          # was computed from. It adds almost nothing when it arrives, but if the
                        # commands stop (the computer stalls) the drivers hold the joints
                        # instead of playing the last torque open-loop. 0 0: pure torque.
  torque_limit: 20.0    # N m at the joint; must not exceed motor torque x gear ratio. Left out
                        # (or 0): each joint's URDF effort limit, which must then exist and fit
                        # the motor

imu:
  source: dds           # only dds so far: sensor_msgs/Imu (best effort), as ROS 2 drivers send
  topic: rt/imu         # DDS topic name (ROS 2 /imu)
  timeout_s: 0.05       # 0.001..10; a gap this long is logged, and damps (IMU timeout) while the MPC drives

safety:
  motor_timeout_s: 0.005      # 0.001..1; a motor without feedback this long: DAMPING
  max_temperature_c: 80.0     # 0..150; hotter of MOS and rotor: DAMPING
  joint_limit_margin: 0.15    # 0..0.5 rad past the joint limits still tolerated (NaN never)
  max_tilt_rad: 0.8           # 0..pi; base z axis against world z: DAMPING
  max_policy_age_s: 0.05      # 0.001..1; a policy older than this while the MPC drives: DAMPING
  stand_up_duration_s: 2.0    # 0.1..30; smoothstep from the current pose to the standing pose
  sit_down_duration_s: 2.0    # 0.1..30; to sitting_pose, then the motors are disabled
  # pd_kp, pd_kd, damping_kd are required: they depend on the robot's size and motors.
  pd_kp: 250.0                # > 0, N m/rad: stand-up / sit-down PD (checked against motor range)
  pd_kd: 3.0                  # >= 0, N m s/rad
  damping_kd: 2.0             # > 0, N m s/rad: DAMPING sends kp = 0, this kd, no torque
  shutdown_damping_s: 0.3     # 0..10; on SIGINT/SIGTERM damp this long, then disable
  joint_limits:               # optional, rad: [lower, upper] replacing the URDF's; with the
    FL_hip_joint: [-0.8, 0.8] # margin they must fit the motor's position range
  sitting_pose:               # optional, rad; joints not listed sit at their standing angle
    FL_thigh_joint: 1.4
    FL_calf_joint: -2.6
    FR_thigh_joint: 1.4
    FR_calf_joint: -2.6
    RL_thigh_joint: 1.4
    RL_calf_joint: -2.6
    RR_thigh_joint: 1.4
    RR_calf_joint: -2.6

# Bounds on DDS commands (transport/dds CommandLimits); min <= max. A key left out is scaled to
# the robot, h = robot.standing_pose's base height, g = 9.81 (shown: what q12's h = 0.2848 gives
# next to the value set here).
commands:
  max_forward_speed: 1.0      # |vx| m/s; default 0.6*sqrt(g*h) (1.00)
  max_lateral_speed: 0.5      # |vy| m/s; default 0.3*sqrt(g*h) (0.50)
  max_yaw_rate: 1.5           # |wz| rad/s; default 0.25*sqrt(g/h) (1.47)
  min_step_period: 0.2        # s; default 1.2*sqrt(h/g) (0.20)
  max_step_period: 1.0        # s; default 6*sqrt(h/g) (1.02)
  min_duty_factor: 0.2        # default 0.2
  max_duty_factor: 1.0        # default 1.0
  min_step_height: 0.0        # m; default 0
  max_step_height: 0.15       # m; default 0.5*h (0.14)
  min_body_height: 0.15       # m; default 0.5*h (0.14)
  max_body_height: 0.40       # m; default 1.4*h (0.40)
  velocity_timeout_s: 0.5     # a velocity older than this decays to zero (a dead sender stops)
  velocity_decay_s: 0.2       # length of that ramp (0: at once)
  command_lease_s: 1.0        # 0..60 s: one commanding participant at a time; it keeps the lease
                              # this long after its last gait/velocity command, others are
                              # refused meanwhile (0: no arbitration). The e-stop always passes.

# Defaults when a command leaves them open; within commands: bounds. Keys left out are scaled to
# h as above.
gaits:
  default: trot               # stand, trot, walk, pace, bound, pronk
  step_period: 0.5            # s, of trot/pace/bound (walk, pronk: their own, below); default 3*sqrt(h/g) (0.51)
  duty_factor: 0.6            # default 0.6
  step_height: 0.11           # m; default 0.385*h (0.110): lifts over blind steps of 0.2 leg lengths
  body_height: 0.285          # m, base above the ground; default h
  capture_gain: -1            # foothold capture-point gain k, s; negative: sqrt(h/g)
  max_step: 0.2               # m, longest step from under the hip; default 0.7*h (0.199)
  # Velocity trim: the MPC tracks the command plus the integral of the estimated speed's
  # shortfall (gain 1/s), bounded to +-limit x |command|. 0 turns it off.
  velocity_trim_gain: 1.0
  velocity_trim_limit: 0.5
  # Per gait: max_speed, its top forward speed (m/s; default commands.max_forward_speed, the
  # walk's 0.45 of it: its cycle is two steps long). The walk and the pronk have their own cycle
  # (period, s) and stance fraction (duty_factor); trot, pace and bound follow step_period and
  # duty_factor above, which commands may change.
  trot: { max_speed: 1.0 }
  walk: { period: 1.0, duty_factor: 0.75, max_speed: 0.45 }  # default 2 x step_period, 0.75
  pace: { max_speed: 1.0 }
  bound: { max_speed: 1.0, step_height_scale: 0.73 }  # x step_height; default 1, the bound's 0.73
  pronk: { period: 0.4, duty_factor: 0.6, max_speed: 1.0 }  # default 0.8 x step_period, 0.6

# The state estimator (daemon/README.md, "State estimator"). Every key is optional. Left out,
# the noises scale with the leg length L (mean hip-to-foot distance in the standing pose, from
# the URDF's kinematics; q12: 0.277 m) as given; the values here are q12's.
estimator:
  # A foot the schedule puts down counts as in contact once its estimated ground force (from the
  # leg's torques) exceeds this fraction of its share of the weight, m*g/4 (m = the URDF's total
  # mass): 0.5 confirms a 2.5 kg robot's feet at ~3 N and a 45 kg robot's at ~55 N; 0 disables
  # the check. Default 0.5; q12's 0.4808 is its former fixed 15 N.
  contact_force_ratio: 0.48083395841747933
  accel_noise: 0.5            # m/s^2, the IMU's acceleration noise (a sensor property); default 0.5
  foot_stance_noise: 0.002    # m/sqrt(s), a stance foot's random walk (slip); default 0.005*L
  foot_swing_noise: 10.0      # m/sqrt(s), a swinging foot is free; default 25*L
  foot_position_noise: 0.005  # m, leg kinematics; default 0.012*L
  foot_velocity_noise: 0.05   # m/s, the no-slip velocity; default 0.12*L per second
  foot_height_noise: 0.005    # m, a stance foot on the ground; default 0.012*L

threads:                      # priority: SCHED_FIFO 1..99, 0 = normal; cpu: -1 = any
  # stack_kb: 64..65536, the thread's stack; resident in full under lock_memory
  control: {priority: 80, cpu: 1, stack_kb: 256}  # the 1 kHz loop; the log says when it cannot get these
  io: {priority: 40, cpu: 0, stack_kb: 512}       # DDS (the IMU arrives here), logging, watchdog
  solver: {priority: 60, cpu: 1, stack_kb: 1024}  # the MPC at solver.rate_hz, and its OpenMP team
  library_stack_kb: 256       # 64..65536, threads of Cyclone DDS and spdlog
  lock_memory: true           # mlockall(MCL_CURRENT | MCL_FUTURE); logged when refused

telemetry:
  joint_states_rate_hz: 200   # 100..1000, rt/joint_states
  status_rate_hz: 20          # 1..1000, rt/quadmpc/status
  odometry_rate_hz: 100       # 1..1000, rt/odom
  tf_rate_hz: 50              # 1..1000, rt/tf: odom -> root link, root link -> every link
  plan_rate_hz: 10            # 0..100, the plan for viewers: rt/quadmpc/plan (quadmpc_msgs/Plan),
                              # rt/quadmpc/plan/path (nav_msgs/Path), rt/quadmpc/plan/markers
                              # (visualization_msgs/MarkerArray); 0: not published
  dds_domain: -1              # -1: ROS_DOMAIN_ID (default 0); else 0..232

# DDS Security (tools/keys/README.md). Without this section ROS 2's ROS_SECURITY_* variables
# decide (off unless ROS_SECURITY_ENABLE=true). Left commented here: the keystore must exist.
# security:
#   keystore: ../keys         # made by tools/keys/quadmpc-keys; relative to this file
#   enclave: /robot           # default /robot
#   enforce: true             # default true: a missing or broken enclave stops the daemon
#   enable: true              # default true when the section is present

solver:                       # the whole-body FDDP MPC of the solver thread
  method: box-fddp            # fddp | box-fddp (torques clamped to the URDF's effort limits) |
                              # proxddp (constraints enforced by the proximal method of
                              # multipliers; solver/README.md, "Constraints and ProxDDP")
  knots: 50                   # 2..100 knots over the horizon
  dt: 0.01                    # 0.001..0.1 s between knots (50 x 0.01 = 0.5 s horizon)
  iterations: 1               # 1..100 FDDP iterations per solve
  threads: 1                  # 1..64 OpenMP threads
  parallel_riccati: auto      # auto | on | off: the backward pass on those threads too, each
                              # knot's Riccati step split by columns (the same gains as the
                              # serial pass). auto times both ways in the first solves and keeps
                              # the faster (it logs its choice); it pays where cores exchange
                              # cache lines fast (quadmpc-bench exchange)
  rate_hz: 100                # solves per second on absolute deadlines (1..1000)
  max_duty_cycle: 0.8         # 0.1..1: the share of its core the solver may take; after a
                              # solve it rests >= solve x (1 - d) / d, so that it never uses up
                              # the core's real-time budget, which it shares with the control loop
  friction_coefficient: 0.7   # 0.01..5, the friction cone's mu
  weights:                    # all >= 0
    base_position: 100.0
    base_orientation: 100.0
    base_linear_velocity: 10.0
    base_angular_velocity: 10.0
    joint_position: 1.0       # towards the standing pose
    joint_velocity: 0.1
    torque: 0.001
    contact_force: 0.0001
    swing_foot: 1000.0        # tracking of the swing trajectory
    friction_cone: 10.0
    terminal_scale: 10.0      # terminal weights = running weights x this
  constraints:                # the conditions stated as constraints: proxddp enforces them,
                              # fddp and box-fddp see them as penalties
    cone_facets: 4            # 3..64 facets of the friction pyramid (8 with proxddp is closer)
    min_normal_force: 0.0     # N, lambda_z >= this on every stance foot
    torque_limits: false      # the URDF's effort limits as a constraint term (box-fddp and
                              # proxddp clamp them anyway: Box-FDDP's projection)
    velocity_limits: false    # the URDF's joint velocity limits
    swing_clearance: false    # swinging feet above the ground the plan assumes
  proxddp:                    # the outer loop (solver/README.md)
    mu_init: 1.0              # a scale of each constraint's penalty (1: the weights' own)
    mu_min: 1.0e-6
    mu_update_factor: 0.1     # mu <- this x mu when a solve's violation misses its tolerance
    primal_tolerance: 1.0e-4  # N, rad, rad/s, m
    dual_tolerance: 1.0e-2
    update_multipliers_at_exit: true  # the MPC form: one damped multiplier step per solve
    multiplier_step: 0.2      # 0..1, beta of nu <- (1 - beta) nu + beta nu_hat
    multiplier_limit: 1000.0  # cap of a multiplier (KKT units)
