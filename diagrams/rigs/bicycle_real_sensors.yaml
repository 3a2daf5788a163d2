# yaml-language-server: $schema=../../docs/schema/rig.schema.json
rigflow_rig: 1
name: bicycle with a lean propeller and its real sensors over UDP (loopback, for the rig emulator)
description: >
  The bicycle of paper 002 in the R = 5 m turn at 6 m/s as diagrams/bicycle_estimated.yaml sees
  it: the rig streams only the lean-rate gyro (ADC counts, zero at 2048), the steering encoder
  (counts) and the rear hub's wheel speed (ADC counts); nothing measures the lean or the steer
  rate, which the diagram's Kalman filter estimates. The hardware replaces the bicycle and its
  propeller; the diagram's sensor blocks pass the channels' values through (on the rig they
  stand for the real sensors), and the emulator streams the same sensor blocks' counts
  (diagrams/rigs/bicycle_real_sensors_plant.yaml). The commands are bicycle_udp.yaml's.
transport: {type: udp, address: 127.0.0.1, port: 47331, host_port: 47332}
period: 1 ms
replaces: [bike, propeller]
# value = raw * scale + offset. Gyro: 1e-3 rad/s per count, 2048 at zero rate. Encoder: 2 pi /
# (4000 counts * 4) rad per count, zero at straight ahead (the index pulse). Wheel speed: 0.005
# m/s per count. limits: while armed, a value outside them is a safety stop (docs/rig.md,
# "Interlocks"); nothing streamed shows the lean, so a fall is stopped by the lean rate.
sensors:
  - {channel: 0, port: bike.lean_rate, scale: 1e-3, offset: -2.048, name: lean_rate, limits: [-1.5, 1.5]}   # rad/s, biased
  - {channel: 1, port: bike.steer, scale: 3.9269908169872415e-04, name: steer, limits: [-1.0, 1.0]}         # rad
  - {channel: 2, port: bike.forward_speed, scale: 0.005, name: speed, limits: [3, 9]}                         # m/s
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  # The propeller (ESC): lean torque; 30 N of thrust on a 1 m arm.
  - {channel: 0, port: propeller.command, scale: 1e-4, limits: [-30, 30], rate_limit: 2000, safe: 0}
  - {channel: 1, port: bike.steer_torque, scale: 1e-4, limits: [-10, 10], rate_limit: 2000, safe: 0}
  - {channel: 2, port: bike.drive_torque, scale: 1e-4, limits: [-40, 40], rate_limit: 4000, safe: 0}
watchdog: 50 ms                # firmware: motors off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
# Safe, unarmed commands until the bicycle rides near the turn's steer near the design speed of
# 6 m/s without swinging, for the dwell. Only what is streamed can be used: not the lean; the
# lean-rate bound is wider than the gyro's 0.005 rad/s bias.
arm_when:
  condition: "abs(steer - 0.1772) < 0.15 and abs(lean_rate) < 0.5 and abs(speed - 6) < 0.5"
  dwell: 20 ms
  disarm_when_lost: false      # the limits stop a falling bicycle
max_saturated: 200 ms          # host: a motor clipped by the envelope this long is a safety stop
