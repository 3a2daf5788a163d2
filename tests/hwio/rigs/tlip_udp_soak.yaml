rigflow_rig: 1
name: tlip over UDP for the fault-injected soak (scripts/soak.sh)
description: >
  As diagrams/rigs/tlip_udp.yaml, with time-outs that tolerate the scheduling stalls of a
  shared machine (the soak must count only the faults it injects), and ports of its own so it
  meets neither a user's emulator nor the loopback tests running beside it.
transport: {type: udp, address: 127.0.0.1, port: 47521, host_port: 47522}
period: 1 ms
replaces: [plant]
sensors:
  - {channel: 0, port: "plant.x[0]", scale: 1e-6}
  - {channel: 1, port: "plant.x[1]", scale: 1e-6}
  - {channel: 2, port: "plant.x[2]", scale: 1e-6}
  - {channel: 3, port: "plant.x[3]", scale: 1e-6}
actuators:
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 250 ms
sensor_timeout: 200 ms
max_consecutive_overruns: 50
