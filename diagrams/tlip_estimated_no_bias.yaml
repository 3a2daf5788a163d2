# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_estimated_no_bias
description: >
  tlip_estimated.yaml with the filter's bias state removed (no bias_on, a 4-entry Qn): the same
  plant, sensors (gyro bias 0.005 rad/s included), covariances and dlqr. The filter takes the
  gyro's bias for a rate, so the estimate and the pendulum drift off the trim;
  tests/diagrams/tlip_estimated_test.cc measures by how much (docs/pendulum.md).
parameters:
  gyro_scale: 1e-3           # rad/s per ADC count
  gyro_density: 2e-4         # (rad/s)/sqrt(Hz)
  gyro_bias: 0.005           # rad/s, what a rest calibration of the zero count leaves
  gyro_drift: 1e-4           # (rad/s^2)/sqrt(Hz)
  encoder_q: 2*pi/(2000*111) # rad per count
  h: 1e-3                    # s, the rig's period
  seed: 1
  sensor_delay: 2            # samples: the sample-and-hold and the link, as tlip_estimated.yaml
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  encoder: {type: encoder_input, counts_per_revolution: 2000, gear_ratio: 111, period: 1 ms, delay: sensor_delay}
  gyro: {type: rate_gyro_input, scale: gyro_scale, zero: 2048, range: 100 deg/s, period: 1 ms,
         noise_density: gyro_density, bias: gyro_bias, bias_drift: gyro_drift, seed: seed, delay: sensor_delay}
  measured: {type: mux, inputs: 2}
  # Offline the sensor blocks output count 0 until their first sample arrives one period late
  # (the gyro then reads -2.048 rad/s); a rig's first frame is already a reading. So for that
  # first period the filter reads the trim's measurement, [theta2 = -20 deg, theta1' = 0].
  first_sample: {type: step, time: sensor_delay*h}
  trim_reading: {type: constant, value: [-20*pi/180, 0]}
  reading: {type: switch, criterion: ">", threshold: 0.5}
  # x_hat = [theta1, theta1', theta2, theta2']; y = [theta2, theta1'] (the bias unmodelled).
  # Rn: quantisation q^2/12 (+ the gyro's white noise density^2 / h). Qn per step: no sensor
  # model gives the plant rows (model error, the sensors' unmodelled sample of delay) nor the
  # bias row's 1e-9 (100 x drift^2 h); tests/diagrams/reference/tlip_estimated_design.py picks
  # them from a grid as those whose linear loop, delay included, is fastest (docs/pendulum.md).
  filter:
    type: kalman_filter
    period: 1 ms
    plant: plant
    fix: {theta2: -20 deg}
    C: [[0, 0, 1, 0], [0, 1, 0, 0]]
    measurement_delay: sensor_delay
    Qn: [1e-14, 1e-8, 1e-10, 1e-8]
    Rn: [encoder_q^2/12, gyro_scale^2/12 + gyro_density^2/h]
  estimate: {type: mux, inputs: 4}
  controller:
    type: dlqr
    period: 1 ms
    plant: plant
    fix: {theta2: -20 deg}
    Q: [10, 0.1, 10, 0.1]
    R: 1
wires:
  - plant.x[2] -> encoder.angle
  - plant.x[1] -> gyro.rate
  - encoder.out -> measured.in0
  - gyro.out -> measured.in1
  - measured.out -> reading.in1
  - first_sample.out -> reading.control
  - trim_reading.out -> reading.in2
  - reading.out -> filter.y
  - controller.u -> filter.u
  - filter.x_hat[0] -> estimate.in0
  - filter.x_hat[1] -> estimate.in1
  - filter.x_hat[2] -> estimate.in2
  - filter.x_hat[3] -> estimate.in3
  - estimate.out -> controller.x
  - controller.u -> plant.V
log: [{plant.x: [rad, rad/s, rad, rad/s]}, {filter.x_hat: [rad, rad/s, rad, rad/s]}, {controller.u: V}]
simulation:
  t_end: 6 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
