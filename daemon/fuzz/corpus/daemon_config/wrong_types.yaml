robot:
  urdf: [robots/q12/robot.urdf]
  feet: FL_foot
  standing_pose: {joints: [1, 2], base_position: {x: 1}}
control: {mode: 7, rate_hz: "1 kHz", torque_limit: -1e999}
safety: {joint_limits: {FL_hip_joint: [0.1], FR_hip_joint: [a, b]}, sitting_pose: 3}
threads: {control: {priority: 1.5, cpu: -2}, lock_memory: maybe}
solver: {knots: 1e9, dt: .nan, weights: {torque: .inf}}
telemetry: {dds_domain: 233.5}
security: {enable: yes, keystore: ~}
gaits: {trot: {max_speed: -1}, hop: {}}
