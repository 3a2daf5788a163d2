# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_estimated
description: >
  bicycle_turn_lq.yaml's loop (the R = 5 m, 6 m/s turn of paper 002, started 5 degrees off the
  optimal posture) fed from the three sensors a real bicycle has instead of its true state: a
  lean-rate gyro on the rear frame (the pendulum's MEMS gyro: 1e-3 rad/s per ADC count, zero at
  count 2048, +-100 deg/s, white noise 2e-4 (rad/s)/sqrt(Hz), a bias of 0.005 rad/s drifting at
  1e-4 (rad/s^2)/sqrt(Hz)), a steering encoder (1000 lines, 4000 counts per revolution of the
  steering motor, 4:1 to the steer axis: 3.93e-4 rad per count) and the wheel speed (the rear
  hub motor controller's low-passed speed estimate through a 12-bit ADC, 0.005 m/s per count,
  white noise 1e-4 (m/s)/sqrt(Hz)). Nothing measures the lean or the steer rate. A 1 kHz
  steady-state Kalman filter on the lean-steer model linearised at the optimal-posture turn (the
  model bicycle_turn_lqr designs on, from the plant route's `fix: {turn_radius,
  forward_speed}`), with the gyro bias as a fifth state, estimates
  [lean, steer, lean rate, steer rate, bias]; the LQ regulator feeds back the first four, the
  speed loop the wheel speed. Sensors and covariances: docs/bicycle.md. The rig file
  diagrams/rigs/bicycle_real_sensors.yaml streams the three sensors' counts.
parameters:
  lean_turn: 0.5839217482    # the optimal posture, for the initial condition and the first
  steer_turn: 0.1772256135   # reading only (printed by rigflow trim, see bicycle_turn_lq.yaml)
  offset: 5 deg
  gyro_scale: 1e-3           # rad/s per ADC count
  gyro_density: 2e-4         # (rad/s)/sqrt(Hz)
  gyro_bias: 0.005           # rad/s, what a rest calibration of the zero count leaves
  gyro_drift: 1e-4           # (rad/s^2)/sqrt(Hz)
  steer_q: 2*pi/(4000*4)     # rad per count
  h: 1e-3                    # s, the rig's period
  seed: 1
blocks:
  speed_reference: {type: constant, value: 6}
  speed_error: {type: sum, signs: "+-"}
  speed_loop: {type: gain, k: 200}
  bike: {type: bicycle_whipple, speed: 6, lean: lean_turn + offset, steer: steer_turn + offset}
  propeller: {type: propeller_thrust, command: torque}
  lean_gyro: {type: rate_gyro_input, scale: gyro_scale, zero: 2048, range: 100 deg/s, period: 1 ms,
              noise_density: gyro_density, bias: gyro_bias, bias_drift: gyro_drift, seed: seed}
  steer_encoder: {type: encoder_input, counts_per_revolution: 4000, gear_ratio: 4, period: 1 ms}
  wheel_speed: {type: analog_input, scale: 0.005, bits: 12, period: 1 ms, noise_density: 1e-4, seed: seed + 1000}
  measured: {type: mux, inputs: 3}
  # Offline the sensor blocks output count 0 until their first sample arrives one period late
  # (the gyro then reads -2.048 rad/s, the wheel speed 0); a rig's first frame is already a
  # reading. So for that first period the loop reads the turn's [steer, lean rate 0, 6 m/s].
  first_sample: {type: step, time: h}
  trim_reading: {type: constant, value: [steer_turn, 0, 6]}
  reading: {type: switch, criterion: ">", threshold: 0.5}
  # x_hat = [lean, steer, lean rate, steer rate, gyro bias]; y = [steer, lean rate + bias].
  # Rn from the sensor models: the encoder's quantisation q^2/12; the gyro's quantisation plus
  # its white noise density^2 / h. Qn per step: no sensor model gives the plant rows. They stand
  # for the torque the model does not know (the propeller's 50 ms lag first), which goes mostly
  # into the steer rate (B: a lean torque accelerates the steer 5.6 times more than the lean);
  # the steer-rate and bias rows were picked from a grid (docs/bicycle.md), the bias row being
  # 100 x the drift's drift^2 h.
  filter:
    type: kalman_filter
    period: 1 ms
    plant: bike
    fix: {turn_radius: 5 m, forward_speed: 6 m/s}
    C: [[0, 1, 0, 0], [0, 0, 1, 0]]
    bias_on: [1]
    Qn: [1e-14, 1e-14, 1e-12, 1e-8, 1e-9]
    Rn: [steer_q^2/12, gyro_scale^2/12 + gyro_density^2/h]
  lq: {type: bicycle_turn_lqr, plant: bike, speed: 6, radius: 5, design: turn,
       Q: [100, 100, 1, 1], R: [0.001, 1]}
wires:
  - bike.lean_rate -> lean_gyro.rate
  - bike.steer -> steer_encoder.angle
  - bike.forward_speed -> wheel_speed.in
  - steer_encoder.out -> measured.in0
  - lean_gyro.out -> measured.in1
  - wheel_speed.out -> measured.in2
  - measured.out -> reading.in1
  - first_sample.out -> reading.control
  - trim_reading.out -> reading.in2
  - reading.out[0:2] -> filter.y
  - lq.u -> filter.u
  - filter.x_hat[0:4] -> lq.x
  - lq.u[0] -> propeller.command
  - propeller.lean_torque -> bike.lean_torque
  - lq.u[1] -> bike.steer_torque
  - speed_reference.out -> speed_error.in0
  - reading.out[2] -> speed_error.in1
  - speed_error.out -> speed_loop.in
  - speed_loop.out -> bike.drive_torque
log: [bike.state, bike.forward_speed, bike.rear_contact, {filter.x_hat: [rad, rad, rad/s, rad/s, rad/s]}, lq.u,
      steer_encoder.out, lean_gyro.out, wheel_speed.out]
simulation:
  t_end: 5 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
