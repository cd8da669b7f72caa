# Anchors, aliases and merge keys: YAML features a hand-edited config may use.
defaults: &pd {pd_kp: 250.0, pd_kd: 3.0}
safety:
  <<: *pd
  damping_kd: 2.0
  motor_timeout_s: &t 0.005
imu: {timeout_s: *t, topic: rt/imu}
robot:
  urdf: robots/q12/robot.urdf
  feet: [FL_foot, FR_foot, RL_foot, RR_foot]
