# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: tlip_printed_matrices
description: >
  Paper 000 with the matrices exactly as printed: A, B of equation (5) and K of equation (6),
  the loop of Fig. 4 closed through the gyro saturation (+-100 deg/s on theta1'), and the
  switching condition (19) with coefficients computed from exp((A - B K) t). As on the paper's
  rig, the printed K acts on the nonlinear plant; the analysis uses the printed A, B, K carried
  by the lqr block. `rigflow analyze` on this file reproduces the paper's
  alpha_min = 0.9257 (-1/alpha = -1.080), the amplitude bound (118.9 deg/s correctly,
  107.5 deg/s by the paper's convention) and the coefficients 63.46, 10.12, 24.87, 4.72.
parameters:
  gyro_range: 100 deg/s
blocks:
  plant:
    type: tlip
    initial: [0.1370, -0.0015, -0.3517, 0.0]
  gyro: {type: saturation, lower: -gyro_range, upper: gyro_range}
  measured: {type: mux, inputs: 4}
  # Equations (5) and (6) as printed; x0, u0 the rounded operating point of the paper.
  controller:
    type: lqr
    A: [[0, 1, 0, 0], [37.70, 0, 3.36, 29.4], [0, 0, 0, 1], [-8.37, 0, 20.64, -62.71]]
    B: [[0], [-9.86], [0], [21.0]]
    K: [[-556.3, -95.7, -217.3, -44.3]]
    x0: [0.136, 0, -0.349, 0]
    u0: [0.4015]
  # Equation (19): coefficients from the printed closed loop, threshold 1.86 rad/s.
  supervisor:
    type: switch_supervisor
    inputs: {x: [theta1, theta1_rate, theta2, theta2_rate]}
    coefficients_from: controller
    coefficients_row: 1
    operating_point_from: controller
    threshold: 1.86
    expressions:
      distinct: "c1*abs(theta1 - x0_1) + c2*abs(theta1_rate - x0_2) + c3*abs(theta2 - x0_3) + c4*abs(theta2_rate - x0_4)"
    modes: [momentum]
wires:
  - plant.x[0] -> measured.in0
  - plant.x[1] -> gyro.in
  - gyro.out -> measured.in1
  - plant.x[2] -> measured.in2
  - plant.x[3] -> measured.in3
  - measured.out -> controller.x
  - controller.u -> plant.V
  - plant.x -> supervisor.x
log: [plant.x, supervisor.distinct]
simulation:
  t_end: 5 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-9, atol: 1e-11}
