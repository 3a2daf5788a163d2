# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: dlqr_double_integrator
description: >
  A discrete LQR around a continuous double integrator, x1' = x2, x2' = u. The dlqr block
  discretises A, B by zero-order hold at its sample period (Ad = [[1, h], [0, 1]],
  Bd = [h^2/2, h]), solves the DARE for Q, R, samples the state every h and holds
  u = -K x until the next sample. At the sample instants the plant state therefore follows
  x[k+1] = (Ad - Bd K) x[k] exactly (tests/blocks/control/dlqr_test.cc computes that recursion;
  `rigflow analyze` prints |eig(Ad - Bd K)|).
blocks:
  plant: {type: state_space, A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0], [0, 1]], D: [[0], [0]], x0: [1, -0.5]}
  controller: {type: dlqr, period: 0.1 s, A: [[0, 1], [0, 0]], B: [[0], [1]], Q: [1, 0.5], R: 0.2}
wires:
  - plant.out -> controller.x
  - controller.u -> plant.in
log: [plant.out, controller.u]
simulation:
  t_end: 6
  dt_out: 0.05
  solver: {method: bdf, rtol: 1e-11, atol: 1e-13}
