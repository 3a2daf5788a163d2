# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_scheduled_single_gain
description: >
  The run of bicycle_scheduled.yaml (acceleration from 3 to 7 m/s, lean-torque pushes of 20 N m
  for 0.2 s at t = 0.5, 2.5, 4.5 and 6.5 s) under one straight-running LQ gain designed at 5 m/s,
  for comparison with the gain schedule (docs/examples.md).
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
  lq: {type: bicycle_turn_lqr, plant: bike, speed: 5, design: straight, Q: [100, 100, 1, 1], R: [0.001, 1]}
wires:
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
log: [bike.lean, bike.steer, bike.forward_speed, lq.u]
simulation:
  t_end: 8 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
