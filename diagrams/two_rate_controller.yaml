# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: two_rate_controller
description: >
  A sampled-data position loop with two rates. The plant is a motor-like double integrator
  with viscous damping, p'' = -a p' + b u (transfer function b / (s (s + a))). A sensor samples
  the position every sensor_period (a zero-order hold); a discrete PD controller runs every
  control_period, offset by control_offset from t = 0, so its hits fall between the sensor's.
  The controller's output is held between its hits, so the plant sees a piecewise-constant
  input and the exact sampled-data solution can be computed with the matrix exponential
  (tests/diagrams/two_rate_controller_test.cc does that).
parameters:
  a: 2                       # velocity damping, 1/s
  b: 2                       # input gain, (m/s^2) per unit of u
  reference: 1               # position set-point
  kp: 4                      # proportional gain
  kd: 1 s                    # derivative gain
  sensor_period: 0.01 s      # position sampling, hits at 0, 0.01, 0.02, ...
  control_period: 0.05 s     # controller rate, hits at 0.025, 0.075, 0.125, ...
  control_offset: 0.025 s
blocks:
  setpoint: {type: constant, value: reference}
  # State x = (position, velocity); both are outputs so both can be logged.
  plant: {type: state_space, A: [[0, 1], [0, -a]], B: [[0], [b]], C: [[1, 0], [0, 1]], x0: [0, 0]}
  sensor: {type: zero_order_hold, period: sensor_period}
  error: {type: sum, signs: "+-"}
  # u[k] = kp e[k] + kd (e[k] - e[k-1]) / control_period, with the state x[k] = e[k-1]:
  #   x[k+1] = e[k],  u[k] = -(kd/T) x[k] + (kp + kd/T) e[k].
  # x0 = reference is the error before the start (plant at rest at 0), so there is no
  # derivative kick at the first hit. Until the first hit (t < control_offset) u is 0.
  controller:
    type: discrete_state_space
    A: [[0]]
    B: [[1]]
    C: [[-kd / control_period]]
    D: [[kp + kd / control_period]]
    x0: [reference]
    period: control_period
    offset: control_offset
wires:
  - plant.out[0] -> sensor.in
  - setpoint.out -> error.in0
  - sensor.out -> error.in1
  - error.out -> controller.in
  - controller.out -> plant.in
log: [plant.out, sensor.out, controller.out]
simulation:
  t_end: 3 s
  dt_out: 0.005 s            # lands on every hit of both rates
  solver: {method: bdf, rtol: 1e-9, atol: 1e-12}
