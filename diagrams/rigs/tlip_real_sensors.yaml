# yaml-language-server: $schema=../../docs/schema/rig.schema.json
rigflow_rig: 1
name: tlip bench with its real sensors over UDP (loopback, for the rig emulator)
description: >
  The two-link inverted pendulum of paper 000 as diagrams/tlip_estimated.yaml sees it: the rig
  streams only the joint encoder (theta2, counts) and the rate gyro (theta1', ADC counts, zero at
  2048); nothing measures theta1 or theta2', which the diagram's Kalman filter estimates. The
  hardware replaces the plant and the two sensor blocks, whose outputs the channels write.
transport: {type: udp, address: 127.0.0.1, port: 47311, host_port: 47312}
period: 1 ms
replaces: [plant, encoder, gyro]
# value = raw * scale + offset. Encoder: 2 pi / (2000 counts * 111) rad per count; the counts
# are zero at the lower link's straight-up pose. Gyro: 1e-3 rad/s per count, 2048 at zero rate.
# limits: while armed, a value outside them is a safety stop (docs/rig.md, "Interlocks").
sensors:
  - {channel: 0, port: "encoder.out", scale: 2.8302636518826966e-05, name: theta2, limits: [-1.2, 1.2]}  # rad
  - {channel: 1, port: "gyro.out", scale: 1e-3, offset: -2.048, name: theta1_rate, limits: [-1.7, 1.7]}  # rad/s, biased
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 50 ms                # firmware: motor off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
# Only theta2 and the (biased) gyro are streamed, so the arm condition cannot see theta1: it
# waits for the waist near its trim (-20 deg) and the lower link at rest; the gyro bound is
# wider than the 0.02 rad/s bias. The limits then stop a falling pendulum by theta2 and the rate.
arm_when:
  condition: "abs(theta2 + 0.349) < 0.05 and abs(theta1_rate) < 0.1"
  dwell: 200 ms
  disarm_when_lost: false
max_saturated: 200 ms          # host: the motor clipped by the envelope this long is a safety stop
