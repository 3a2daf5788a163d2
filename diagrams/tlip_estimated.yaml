# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_estimated
description: >
  Paper 000's pendulum balanced from the two sensors a real one has: the joint encoder
  (theta2; 2000 counts per motor revolution behind the 111:1 gear, 2.83e-5 rad per count) and the
  rate gyro (theta1'; 1e-3 rad/s per ADC count, zero at count 2048, saturating at +-100 deg/s,
  white noise 2e-4 (rad/s)/sqrt(Hz), a bias of 0.005 rad/s that drifts at 1e-4 (rad/s^2)/sqrt(Hz)).
  Nothing measures theta1 or theta2'. A 1 kHz steady-state Kalman filter on the plant's
  linearisation at the trim (theta2 = -20 deg), augmented with the gyro bias as a fifth state,
  estimates [theta1, theta1', theta2, theta2', bias]; the 1 kHz dlqr of tlip_discrete_lqr.yaml
  feeds back the first four. Covariances from the sensor models: docs/pendulum.md.
  tlip_estimated_no_bias.yaml is this diagram without the bias state. The rig file
  diagrams/rigs/tlip_real_sensors.yaml streams the two sensors' counts.
  tests/diagrams/tlip_estimated_test.cc runs all seven Table 2 states with 10 noise seeds each.
parameters:
  gyro_scale: 1e-3           # rad/s per ADC count
  gyro_density: 2e-4         # (rad/s)/sqrt(Hz)
  gyro_bias: 0.005           # rad/s, what a rest calibration of the zero count leaves
  gyro_drift: 1e-4           # (rad/s^2)/sqrt(Hz)
  encoder_q: 2*pi/(2000*111) # rad per count
  h: 1e-3                    # s, the rig's period
  # Samples from a sensor's sample to the filter: the firmware's sample-and-hold (1) and the
  # link (1: the host reads a frame sent during its last period, docs/pendulum.md).
  sensor_delay: 2
  seed: 1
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
  # x_hat = [theta1, theta1', theta2, theta2', gyro bias]; y = [theta2, theta1' + bias].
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
    bias_on: [1]
    measurement_delay: sensor_delay
    Qn: [1e-14, 1e-8, 1e-10, 1e-8, 1e-9]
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
log: [{plant.x: [rad, rad/s, rad, rad/s]}, {filter.x_hat: [rad, rad/s, rad, rad/s, rad/s]}, {controller.u: V}, {encoder.out: rad}, {gyro.out: rad/s}]
simulation:
  t_end: 6 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
