rigflow_rig: 1
name: tlip with its gyro as an hwio block (loopback tests)
description: >
  The hardware replaces the plant and the gyro block: the gyro channel carries ADC counts
  (scale = the block's rad/s per count, 100 deg/s over 2048 counts), written into gyro.out.
transport: {type: udp, address: 127.0.0.1, port: 47511, host_port: 47512}
period: 1 ms
replaces: [plant, gyro]
sensors:
  - {channel: 0, port: "plant.x[0]", scale: 1e-6}
  - {channel: 1, port: gyro.out, scale: 8.522115488253562e-4}  # (100 deg/s) / 2048 counts, rad/s
  - {channel: 2, port: "plant.x[2]", scale: 1e-6}
  - {channel: 3, port: "plant.x[3]", scale: 1e-6}
actuators:
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 250 ms
sensor_timeout: 200 ms
max_consecutive_overruns: 50
