# yaml-language-server: $schema=../../docs/schema/rig.schema.json
rigflow_rig: 1
name: bicycle with a lean propeller over UDP (loopback, for the rig emulator)
description: >
  The bicycle of paper 002 in the R = 5 m turn at 6 m/s, diagrams/bicycle_turn_lq.yaml. The
  hardware replaces the bicycle and its propeller: the bicycle's state and forward speed come
  from the rig (lean and steer encoders, two rate gyros, a wheel speed sensor); the lean-torque
  command goes to the propeller's ESC, the steer torque to the steering motor, the drive
  torque to the rear hub motor. The commands are torques because the LQ design of paper 002
  commands torques.
transport: {type: udp, address: 127.0.0.1, port: 47321, host_port: 47322}
period: 1 ms
replaces: [bike, propeller]
sensors:                       # value = raw * scale + offset
  - {channel: 0, port: "bike.state[0]", scale: 1e-6}   # lean (rad)
  - {channel: 1, port: "bike.state[1]", scale: 1e-6}   # steer (rad)
  - {channel: 2, port: "bike.state[2]", scale: 1e-6}   # lean rate (rad/s)
  - {channel: 3, port: "bike.state[3]", scale: 1e-6}   # steer rate (rad/s)
  - {channel: 4, port: bike.forward_speed, scale: 1e-6} # m/s
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  # The propeller (ESC): lean torque; 30 N of thrust on a 1 m arm.
  - {channel: 0, port: propeller.command, scale: 1e-4, limits: [-30, 30], rate_limit: 2000, safe: 0}
  - {channel: 1, port: bike.steer_torque, scale: 1e-4, limits: [-10, 10], rate_limit: 2000, safe: 0}
  - {channel: 2, port: bike.drive_torque, scale: 1e-4, limits: [-40, 40], rate_limit: 4000, safe: 0}
watchdog: 50 ms                # firmware: motors off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
