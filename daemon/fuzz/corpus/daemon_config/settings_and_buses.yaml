# --set safety.motor_timeout_s=0.2
# --set solver.knots=20
# --set nosection
# --bus FL=udp://127.0.0.1:47001
# --bus XX
buses:
  FL: {interface: can0, bitrate: 1000000}
motors:
  - joint: FL_hip_joint
    bus: FL
    can_id: 0x01
    master_id: 0x11
    model: DM-J8009
robot:
  urdf: robots/q12/robot.urdf
safety: {pd_kp: 250.0, pd_kd: 3.0, damping_kd: 2.0}
