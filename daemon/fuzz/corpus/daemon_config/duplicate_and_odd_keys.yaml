robot: {urdf: robots/q12/robot.urdf}
robot: {urdf: robots/pico/robot.urdf}
"control": {"rate_hz": 0x3E8}
? [imu]
: {timeout_s: 1}
1: one
~: null key
