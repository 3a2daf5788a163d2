rigflow: 1
name: tlip_gyro_plant
description: >
  The emulator's side of tests/hwio/rigs/tlip_gyro_rig.yaml: the pendulum and its gyro, the
  gyro modelled offline by the same rate_gyro_input (saturation, 12-bit quantisation).
parameters:
  range: 100 deg/s
  counts_per_rad_s: 2048 / range
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  gyro: {type: rate_gyro_input, scale: 1 / counts_per_rad_s, range: range, period: 1 ms}
  motor: {type: constant, value: 0}
wires:
  - motor.out -> plant.V
  - plant.x[1] -> gyro.rate
log: [plant.x, gyro.out, motor.out]
