# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_route
description: >
  Paper 002's future work: a route straight -> R = 5 m right turn -> straight for the
  nonlinear bicycle with the propeller, scheduled by a switch_supervisor between two LQ
  regulators: one designed at upright straight running, one at the R = 5 m optimal posture
  (with feed-forward of its holding torques), both designed when the diagram is built. The
  turn begins when the rear contact is turn_start along the straight and ends after a heading
  change of turn_angle (straightening up, the bicycle turns on to a heading of about 213
  degrees at 3 m/s and 237 degrees at 6 m/s, then runs straight).
  bumpless_transfer hands the command from one regulator to the other: at a switch it carries
  the outgoing command over and lets the difference decay with transfer_time, so the
  commanded torques do not jump (set transfer_time=0 for a plain switch: the lean torque
  command then jumps by 80-150 N m). The same proportional speed loop as bicycle_turn_lq.yaml.
  Run at 3 m/s with --set speed=3.
parameters:
  speed: 6 m/s
  turn_start: 10 m
  turn_angle: 180 deg
  transfer_time: 0.3 s
blocks:
  speed_reference: {type: constant, value: speed}
  speed_error: {type: sum, signs: "+-"}
  speed_loop: {type: gain, k: 200}
  bike: {type: bicycle_whipple, speed: speed}
  propeller: {type: propeller_thrust, command: torque}
  straight_lq: {type: bicycle_turn_lqr, plant: bike, speed: speed, design: straight,
                Q: [100, 100, 1, 1], R: [0.001, 1]}
  turn_lq: {type: bicycle_turn_lqr, plant: bike, speed: speed, radius: 5, design: turn,
            Q: [100, 100, 1, 1], R: [0.001, 1]}
  route:
    type: switch_supervisor
    inputs: {position: [x, y], yaw: 1}
    parameters: {turn_start: turn_start, turn_angle: turn_angle}
    modes: [approach, turn, leave]
    transitions:
      - {from: approach, to: turn, guard: "x >= turn_start"}
      - {from: turn, to: leave, guard: "yaw >= turn_angle"}
  # mode 0 (approach) and 2 (leave) pass the straight-running LQ, mode 1 the turn's.
  transfer: {type: bumpless_transfer, inputs: 3, width: 2, time_constant: transfer_time}
wires:
  - bike.state -> straight_lq.x
  - bike.state -> turn_lq.x
  - bike.rear_contact -> route.position
  - bike.yaw -> route.yaw
  - route.mode -> transfer.mode
  - straight_lq.u -> transfer.in0
  - turn_lq.u -> transfer.in1
  - straight_lq.u -> transfer.in2
  - transfer.out[0] -> propeller.command
  - propeller.lean_torque -> bike.lean_torque
  - transfer.out[1] -> bike.steer_torque
  - speed_reference.out -> speed_error.in0
  - bike.forward_speed -> speed_error.in1
  - speed_error.out -> speed_loop.in
  - speed_loop.out -> bike.drive_torque
log: [bike.lean, bike.steer, bike.yaw, bike.forward_speed, bike.rear_contact, route.mode, transfer.out,
      straight_lq.u, turn_lq.u, propeller.lean_torque, propeller.thrust]
simulation:
  t_end: 12 s
  dt_out: 0.01 s
  solver: {method: bdf, rtol: 1e-8, atol: 1e-10}
