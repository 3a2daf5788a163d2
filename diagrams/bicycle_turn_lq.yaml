rigflow: 1
name: bicycle_turn_lq
description: >
  Paper 002, Figs. 6-8: the nonlinear bicycle in an R = 5 m turn at 6 m/s, held by an LQ
  regulator designed at the turn's optimal posture, with the steer torque and a propeller
  (lean torque) together and feed-forward of the equilibrium steer torque (the lean torque
  of the optimal posture is zero). Started 5 degrees off the posture in lean and steer. A
  proportional drive-torque loop holds the forward speed (the 4-state design model assumes a
  constant speed; without it the perturbation trades speed for lean and the bicycle settles
  in a different turn).
  A, B, the posture and the steer torque were printed by
    rigflow turn diagrams/bicycle_free.yaml --block bike --radius 5 --speed 6 --json
  (the lqr block cannot yet trim a bicycle itself: its 10-state linearisation has
  uncontrollable integrators - position, heading, wheel angles - so A and B are given here).
parameters:
  lean_turn: 0.5839217482
  steer_turn: 0.1772256135
  steer_torque_turn: 0.3811247819
  offset: 5 deg
blocks:
  speed_reference: {type: constant, value: 6}
  speed_error: {type: sum, signs: "+-"}
  speed_loop: {type: gain, k: 200}
  bike: {type: bicycle_whipple, speed: 6, lean: lean_turn + offset, steer: steer_turn + offset}
  propeller: {type: propeller_thrust, command: torque}
  lq:
    type: lqr
    A: [[0, 0, 1, 0], [0, 0, 0, 1], [9.550300812, -27.10715272, -0.7361545685, -2.313865362],
        [4.165593543, -43.14174495, 24.82622228, -15.9276397]]
    B: [[0, 0], [0, 0], [0.0134738699, -0.07583558817], [-0.07583558817, 5.630325467]]
    x0: [lean_turn, steer_turn, 0, 0]
    u0: [0, steer_torque_turn]
    Q: [100, 100, 1, 1]
    R: [[0.001, 0], [0, 1]]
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
