# yaml-language-server: $schema=../docs/schema/diagram.schema.json
rigflow: 1
name: bicycle_free
description: >
  The uncontrolled benchmark bicycle (nonlinear Whipple model) at 5 m/s, started with a lean
  rate of 0.5 rad/s. Inside the self-stable speed range (4.29 to 6.02 m/s) the weave decays;
  run with --set bike.speed=3 to see it fall. `rigflow trim diagrams/bicycle_free.yaml
  --block bike --turn-radius 5 --speed 6` finds the optimal-posture steady turn.
parameters:
  speed: 5 m/s
blocks:
  zero: {type: constant, value: 0}
  bike: {type: bicycle_whipple, speed: speed, lean_rate: 0.5}
wires:
  - zero.out -> bike.lean_torque
  - zero.out -> bike.steer_torque
  - zero.out -> bike.drive_torque
log: [bike.lean, bike.steer, bike.yaw, bike.forward_speed, bike.energy, bike.rear_contact, bike.front_contact]
simulation:
  t_end: 10 s
  dt_out: 0.01 s
  solver: {method: adams, rtol: 1e-10, atol: 1e-12}
