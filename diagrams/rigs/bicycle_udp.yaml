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
# limits: while armed, a value outside them is a safety stop (docs/rig.md, "Interlocks").
sensors:                       # value = raw * scale + offset
  - {channel: 0, port: "bike.state[0]", scale: 1e-6, name: lean, limits: [-1.0, 1.0]}   # rad
  - {channel: 1, port: "bike.state[1]", scale: 1e-6, name: steer, limits: [-1.0, 1.0]}  # rad
  - {channel: 2, port: "bike.state[2]", scale: 1e-6, name: lean_rate}                   # rad/s
  - {channel: 3, port: "bike.state[3]", scale: 1e-6, name: steer_rate}                  # rad/s
  - {channel: 4, port: bike.forward_speed, scale: 1e-6, name: speed, limits: [3, 9]}    # m/s
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  # The propeller (ESC): lean torque; 30 N of thrust on a 1 m arm.
  - {channel: 0, port: propeller.command, scale: 1e-4, limits: [-30, 30], rate_limit: 2000, safe: 0}
  - {channel: 1, port: bike.steer_torque, scale: 1e-4, limits: [-10, 10], rate_limit: 2000, safe: 0}
  - {channel: 2, port: bike.drive_torque, scale: 1e-4, limits: [-40, 40], rate_limit: 4000, safe: 0}
watchdog: 50 ms                # firmware: motors off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
# Safe, unarmed commands until the bicycle rides near the turn's posture (lean 0.5839 rad,
# steer 0.1772 rad) near the design speed of 6 m/s, without swinging, for the dwell.
arm_when:
  condition: "abs(lean - 0.5839) < 0.15 and abs(steer - 0.1772) < 0.15 and abs(lean_rate) < 0.5 and abs(steer_rate) < 1 and abs(speed - 6) < 0.5"
  dwell: 20 ms
  disarm_when_lost: false      # the limits stop a falling bicycle
max_saturated: 200 ms          # host: a motor clipped by the envelope this long is a safety stop
