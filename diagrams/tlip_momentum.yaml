# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_momentum
description: >
  Paper 000, Fig. 4: the two-link inverted pendulum balancing on one edge by swinging its upper
  body (the momentum strategy). G is the nonlinear plant of equation (1) (errata fixed), P the
  rate gyro's saturation at +-100 deg/s on the theta1' channel (CRS03-02), K the LQR of
  equation (6) designed here from the plant: trimmed at theta2 = -20 deg (equation (4) gives
  theta1 = 0.135607 rad, V0 = 0.4015 V), linearised (equation (5)), Q = diag(10, 0.1, 10, 0.1),
  R = 1. The initial state is the first row of Table 2; set another with
  --set plant.initial=[...].
parameters:
  gyro_range: 100 deg/s
blocks:
  # G: equation (1). State [theta1, theta1', theta2, theta2'].
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  # P = diag(1, alpha, 1, 1): only the gyro channel theta1' saturates (equations (7)-(12)).
  gyro: {type: saturation, lower: -gyro_range, upper: gyro_range}
  measured: {type: mux, inputs: 4}
  # K: u = V0 - K (x - x_eq), equation (6) about the trim of equation (4).
  controller:
    type: lqr
    plant: plant
    fix: {theta2: -20 deg}
    Q: [10, 0.1, 10, 0.1]
    R: 1
    # `rigflow rt --monitor` may change these while running (docs/monitor.md).
    tunable: [K, x0, u0]
wires:
  - plant.x[0] -> measured.in0
  - plant.x[1] -> gyro.in
  - gyro.out -> measured.in1
  - plant.x[2] -> measured.in2
  - plant.x[3] -> measured.in3
  - measured.out -> controller.x
  - controller.u -> plant.V
log: [{plant.x: [rad, rad/s, rad, rad/s]}, {gyro.out: rad/s}, {controller.u: V}, {plant.center_of_mass_angle: rad}]
simulation:
  t_end: 6 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-11}
