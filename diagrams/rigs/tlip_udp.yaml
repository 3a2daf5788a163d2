# yaml-language-server: $schema=../../docs/schema/rig.schema.json
rigflow_rig: 1
name: tlip bench over UDP (loopback, for the rig emulator)
description: >
  The two-link inverted pendulum of paper 000. The hardware replaces the plant block of
  diagrams/tlip_momentum.yaml: its state comes from the rig, its motor voltage goes to it.
transport: {type: udp, address: 127.0.0.1, port: 47311, host_port: 47312}
period: 1 ms
replaces: [plant]
# limits: while armed, a value outside them is a safety stop (docs/rig.md, "Interlocks").
sensors:                       # value = raw * scale + offset
  - {channel: 0, port: "plant.x[0]", scale: 1e-6, name: theta1, limits: [-0.15, 0.45]}       # rad
  - {channel: 1, port: "plant.x[1]", scale: 1e-6, name: theta1_rate, limits: [-1.7, 1.7]}  # rad/s, the rate gyro
  - {channel: 2, port: "plant.x[2]", scale: 1e-6, name: theta2, limits: [-1.2, 1.2]}        # rad, the joint encoder
  - {channel: 3, port: "plant.x[3]", scale: 1e-6, name: theta2_rate, limits: [-8, 8]}      # rad/s
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 50 ms                # firmware: motor off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
# Safe, unarmed commands until the pendulum has rested near the trim of equation (4)
# (theta1 = 0.1356 rad, theta2 = -20 deg) for the dwell.
arm_when:
  condition: "abs(theta1 - 0.1356) < 0.03 and abs(theta1_rate) < 0.3 and abs(theta2 + 0.349) < 0.05 and abs(theta2_rate) < 0.5"
  dwell: 20 ms
  disarm_when_lost: false      # the limits stop a falling pendulum; a pushed one may recover
max_saturated: 200 ms          # host: the motor clipped by the envelope this long is a safety stop
