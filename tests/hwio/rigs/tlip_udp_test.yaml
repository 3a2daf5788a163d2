rigflow_rig: 1
name: tlip over UDP for the loopback tests
description: >
  As diagrams/rigs/tlip_udp.yaml, with time-outs that tolerate the scheduling stalls of a
  shared test machine, and ports of its own so it does not meet a user's emulator.
transport: {type: udp, address: 127.0.0.1, port: 47411, host_port: 47412}
period: 1 ms
replaces: [plant]
sensors:
  - {channel: 0, port: "plant.x[0]", scale: 1e-6}
  - {channel: 1, port: "plant.x[1]", scale: 1e-6, stuck_timeout: 400 ms}
  - {channel: 2, port: "plant.x[2]", scale: 1e-6}
  - {channel: 3, port: "plant.x[3]", scale: 1e-6}
actuators:
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 250 ms
sensor_timeout: 200 ms
max_consecutive_overruns: 50
