# yaml-language-server: $schema=../../docs/schema/rig.schema.json
rigflow_rig: 1
name: tlip bench over UDP (loopback, for the rig emulator)
description: >
  The two-link inverted pendulum of paper 000. The hardware replaces the plant block of
  diagrams/tlip_momentum.yaml: its state comes from the rig, its motor voltage goes to it.
transport: {type: udp, address: 127.0.0.1, port: 47311, host_port: 47312}
period: 1 ms
replaces: [plant]
sensors:                       # value = raw * scale + offset
  - {channel: 0, port: "plant.x[0]", scale: 1e-6}   # theta1 (rad)
  - {channel: 1, port: "plant.x[1]", scale: 1e-6}   # theta1' (rad/s), the rate gyro
  - {channel: 2, port: "plant.x[2]", scale: 1e-6}   # theta2 (rad), the joint encoder
  - {channel: 3, port: "plant.x[3]", scale: 1e-6}   # theta2' (rad/s)
actuators:                     # raw = round((value - offset) / scale); the envelope is mandatory
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 50 ms                # firmware: motor off when commands stop for this long
sensor_timeout: 10 ms          # host: safe state and stop when sensor frames stop this long
max_consecutive_overruns: 20
