rigflow_rig: 1
transport: {type: udp, port: 47400}
period: 1 ms
actuators:
  - {channel: 0, port: plant.V, limits: [-12 V, 12 V], rate_limit: 1000 V/s, safe: 0}
heartbeat: 1 m
