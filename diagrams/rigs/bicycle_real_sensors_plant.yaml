# yaml-language-server: $schema=../../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_real_sensors_plant
description: >
  The plant behind the rig emulator for bicycle_real_sensors.yaml: bicycle_rig_plant's Whipple
  bicycle with its propeller (bicycle_plant.yaml), started 5 degrees off the R = 5 m, 6 m/s
  turn's posture, read by the same three sensor blocks as diagrams/bicycle_estimated.yaml (same
  counts, noise, bias and seed), so the emulator streams what the offline diagram's sensors
  measure (hwio/rig_binding.h, sensor_model_block). The constants stand for the three torque
  commands; the emulator replaces them with the commands from the host.
parameters:
  lean_turn: 0.5839217482
  steer_turn: 0.1772256135
  offset: 5 deg
  seed: 1
blocks:
  # lean_stop: where it lies on its side (an assumption, docs/rig.md). The rig file's lean-rate
  # limit stops a falling bicycle before it gets there.
  bike: {type: bicycle_whipple, speed: 6, lean: lean_turn + offset, steer: steer_turn + offset, lean_stop: 1.2}
  propeller: {type: propeller_thrust, command: torque}
  lean_gyro: {type: rate_gyro_input, scale: 1e-3, zero: 2048, range: 100 deg/s, period: 1 ms,
              noise_density: 2e-4, bias: 0.005, bias_drift: 1e-4, seed: seed}
  steer_encoder: {type: encoder_input, counts_per_revolution: 4000, gear_ratio: 4, period: 1 ms}
  wheel_speed: {type: analog_input, scale: 0.005, bits: 12, period: 1 ms, noise_density: 1e-4, seed: seed + 1000}
  lean_command: {type: constant, value: 0}
  steer_command: {type: constant, value: 0}
  drive_command: {type: constant, value: 0}
wires:
  - lean_command.out -> propeller.command
  - propeller.lean_torque -> bike.lean_torque
  - steer_command.out -> bike.steer_torque
  - drive_command.out -> bike.drive_torque
  - bike.lean_rate -> lean_gyro.rate
  - bike.steer -> steer_encoder.angle
  - bike.forward_speed -> wheel_speed.in
log: [bike.state, bike.forward_speed, bike.rear_contact, lean_gyro.out, steer_encoder.out, wheel_speed.out]
