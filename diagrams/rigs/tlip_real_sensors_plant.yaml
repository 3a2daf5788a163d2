# yaml-language-server: $schema=../../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_real_sensors_plant
description: >
  The plant behind the rig emulator for tlip_real_sensors.yaml: the pendulum of paper 000
  (equation 1) from the first row of Table 2, with the two sensors a real one has, modelled as
  diagrams/tlip_estimated.yaml models them offline (the same blocks, so the same code). The
  emulator streams each sensor block's output on the channel whose port it reads: the encoder's
  theta2 and the gyro's biased, noisy theta1' as counts. The firmware samples at its own tick and
  sends the sample one period later (delay 1); the link adds the rest of the latency that the
  diagram's sensor_delay models. The constant feeding plant.V stands for the motor command; the
  emulator replaces it with the commands that arrive from the host.
parameters:
  seed: 11
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
    tilt_stops: [-90 deg, 90 deg]   # the floor (docs/rig.md, "The emulated rig at its edges")
  encoder: {type: encoder_input, counts_per_revolution: 2000, gear_ratio: 111, period: 1 ms}
  gyro: {type: rate_gyro_input, scale: 1e-3, zero: 2048, range: 100 deg/s, period: 1 ms,
         noise_density: 2e-4, bias: 0.005, bias_drift: 1e-4, seed: seed}
  motor: {type: constant, value: 0}
wires:
  - motor.out -> plant.V
  - plant.x[2] -> encoder.angle
  - plant.x[1] -> gyro.rate
log: [plant.x, motor.out, encoder.out, gyro.out]
