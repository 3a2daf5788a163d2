rigflow: 1
name: tlip_gyro_host
description: >
  tests/hwio/rig_hwio_block_test.cc: diagrams/tlip_momentum.yaml with the gyro as an hwio
  rate_gyro_input (100 deg/s range, 12-bit ADC) instead of a saturation. On the rig the
  hardware replaces it: its output is the rig's gyro channel.
parameters:
  range: 100 deg/s
  counts_per_rad_s: 2048 / range
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  gyro: {type: rate_gyro_input, scale: 1 / counts_per_rad_s, range: range, period: 1 ms}
  measured: {type: mux, inputs: 4}
  controller:
    type: lqr
    plant: plant
    fix: {theta2: -20 deg}
    Q: [10, 0.1, 10, 0.1]
    R: 1
wires:
  - plant.x[0] -> measured.in0
  - plant.x[1] -> gyro.rate
  - gyro.out -> measured.in1
  - plant.x[2] -> measured.in2
  - plant.x[3] -> measured.in3
  - measured.out -> controller.x
  - controller.u -> plant.V
log: [gyro.out, controller.u]
