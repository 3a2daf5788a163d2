# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_scheduled
description: >
  Paper 002's bicycle under a gain-scheduled straight-running LQ regulator: the gains are
  designed at upright straight running at 2, 3, ..., 8 m/s (bicycle_turn_lqr, design: straight,
  the weights of bicycle_straight_lq.yaml) and interpolated on the measured forward speed by a
  lookup_table whose rows the design stage fills (rows_from). The speed loop accelerates the
  bicycle from 3 to 7 m/s (1 m/s^2 from t = 1 s to 5 s) while lean-torque pushes of 20 N m for
  0.2 s at t = 0.5, 2.5, 4.5 and 6.5 s (at about 3, 4.5, 6.5 and 7 m/s) tip it off upright.
  bicycle_scheduled_single_gain.yaml is the same run under the one gain designed at 5 m/s
  (docs/examples.md compares them).
parameters:
  push: 20
blocks:
  speed_ramp: {type: ramp, initial_value: 3, slope: 1, start_time: 1 s}
  speed_reference: {type: saturation, lower: 0, upper: 7}
  speed_error: {type: sum, signs: "+-"}
  speed_loop: {type: gain, k: 200}
  bike: {type: bicycle_whipple, speed: 3}
  propeller: {type: propeller_thrust, command: torque}
  push_torque: {type: pulse, period: 2 s, width: 0.2 s, delay: 0.5 s, high: push}
  lean_torque: {type: sum, signs: "++"}
  lq2: {type: bicycle_turn_lqr, plant: bike, speed: 2, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq3: {type: bicycle_turn_lqr, plant: bike, speed: 3, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq4: {type: bicycle_turn_lqr, plant: bike, speed: 4, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq5: {type: bicycle_turn_lqr, plant: bike, speed: 5, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq6: {type: bicycle_turn_lqr, plant: bike, speed: 6, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq7: {type: bicycle_turn_lqr, plant: bike, speed: 7, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  lq8: {type: bicycle_turn_lqr, plant: bike, speed: 8, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
  gains: {type: lookup_table, breakpoints: [2, 3, 4, 5, 6, 7, 8], rows_from: [lq2, lq3, lq4, lq5, lq6, lq7, lq8],
          width: 8}
  lq: {type: variable_state_feedback}
wires:
  # The designs read the plant; their own outputs are not used.
  - bike.state -> lq2.x
  - bike.state -> lq3.x
  - bike.state -> lq4.x
  - bike.state -> lq5.x
  - bike.state -> lq6.x
  - bike.state -> lq7.x
  - bike.state -> lq8.x
  - bike.forward_speed -> gains.in
  - gains.out -> lq.K
  - bike.state -> lq.x
  - lq.u[0] -> propeller.command
  - propeller.lean_torque -> lean_torque.in0
  - push_torque.out -> lean_torque.in1
  - lean_torque.out -> bike.lean_torque
  - lq.u[1] -> bike.steer_torque
  - speed_ramp.out -> speed_reference.in
  - speed_reference.out -> speed_error.in0
  - bike.forward_speed -> speed_error.in1
  - speed_error.out -> speed_loop.in
  - speed_loop.out -> bike.drive_torque
log: [bike.lean, bike.steer, bike.forward_speed, lq.u, gains.out]
simulation:
  t_end: 8 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
