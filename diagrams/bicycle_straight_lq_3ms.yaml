# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_straight_lq_3ms
description: >
  Paper 002, Figs. 7-8, the earlier approach: the same start (5 degrees off the R = 5 m,
  3 m/s optimal posture in lean and steer) under an LQ regulator designed at upright straight
  running (the benchmark's linear model at 3 m/s, operating point zero), with the same weights
  and speed loop as bicycle_turn_lq_3ms.yaml. It does not return to the turn: it regulates lean
  and steer towards upright, leaving a large steady offset from the turn's posture.
  The regulator is designed when the diagram is built (bicycle_turn_lqr, design: straight).
parameters:
  lean_turn: 0.172500824
  steer_turn: 0.2083565479
  offset: 5 deg
blocks:
  speed_reference: {type: constant, value: 3}
  speed_error: {type: sum, signs: "+-"}
  speed_loop: {type: gain, k: 200}
  bike: {type: bicycle_whipple, speed: 3, lean: lean_turn + offset, steer: steer_turn + offset}
  propeller: {type: propeller_thrust, command: torque}
  lq: {type: bicycle_turn_lqr, plant: bike, speed: 3, radius: 5, design: straight,
       Q: [100, 100, 1, 1], R: [0.001, 1]}
wires:
  - bike.state -> lq.x
  - lq.u[0] -> propeller.command
  - propeller.lean_torque -> bike.lean_torque
  - lq.u[1] -> bike.steer_torque
  - speed_reference.out -> speed_error.in0
  - bike.forward_speed -> speed_error.in1
  - speed_error.out -> speed_loop.in
  - speed_loop.out -> bike.drive_torque
log: [bike.lean, bike.steer, bike.forward_speed, bike.rear_contact, lq.u, propeller.thrust]
simulation:
  t_end: 5 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
