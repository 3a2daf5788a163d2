# yaml-language-server: $schema=../../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_rig_plant
description: >
  The plant behind the rig emulator for bicycle_udp.yaml: paper 002's nonlinear Whipple
  bicycle with the propeller lean actuator, started where diagrams/bicycle_turn_lq.yaml starts
  (5 degrees off the R = 5 m, 6 m/s turn's posture in lean and steer). The constants stand
  for the three torque commands; the emulator replaces them with the commands from the host.
parameters:
  lean_turn: 0.5839217482
  steer_turn: 0.1772256135
  offset: 5 deg
blocks:
  # lean_stop: where it lies on its side (an assumption, docs/rig.md), beyond the rig file's
  # lean limit of 1 rad so that the interlock acts first.
  bike: {type: bicycle_whipple, speed: 6, lean: lean_turn + offset, steer: steer_turn + offset, lean_stop: 1.2}
  propeller: {type: propeller_thrust, command: torque}
  lean_command: {type: constant, value: 0}
  steer_command: {type: constant, value: 0}
  drive_command: {type: constant, value: 0}
wires:
  - lean_command.out -> propeller.command
  - propeller.lean_torque -> bike.lean_torque
  - steer_command.out -> bike.steer_torque
  - drive_command.out -> bike.drive_torque
log: [bike.lean, bike.steer, bike.forward_speed, bike.rear_contact, propeller.thrust]
