rigflow_rig: 1
name: tlip over UDP, its four states from noisy 24-bit sensors (issue 17, part 3)
description: >
  diagrams/rigs/tlip_udp.yaml's pendulum for the fit's validation in the loop
  (tests/hwio/rig_fit_loop_test.cc): every state on a channel (so the twin can resynchronise and
  the fit can start each segment from the measured state), read by the emulator's analog_input
  blocks (tlip_fit_plant.yaml) as 24-bit counts of 1e-6 around zero (offset -8.388608, count
  2^23 at 0). Time-outs for a shared test machine, as tests/hwio/rigs/tlip_udp_test.yaml.
transport: {type: udp, address: 127.0.0.1, port: 47431, host_port: 47432}
period: 1 ms
replaces: [plant]
sensors:
  - {channel: 0, port: "plant.x[0]", scale: 1e-6, offset: -8.388608, name: theta1}
  - {channel: 1, port: "plant.x[1]", scale: 1e-6, offset: -8.388608, name: theta1_rate}
  - {channel: 2, port: "plant.x[2]", scale: 1e-6, offset: -8.388608, name: theta2}
  - {channel: 3, port: "plant.x[3]", scale: 1e-6, offset: -8.388608, name: theta2_rate}
actuators:
  - {channel: 0, port: plant.V, scale: 1e-4, limits: [-12, 12], rate_limit: 20000, safe: 0}
watchdog: 250 ms
sensor_timeout: 200 ms
max_consecutive_overruns: 50
# The emulated firmware samples at its tick and sends the sample a tick later (the sensor
# blocks' delay 1), and applies a command at its tick after it arrived: two ticks in all.
twin: {resync: 0.25 s, command_delay: 2}
