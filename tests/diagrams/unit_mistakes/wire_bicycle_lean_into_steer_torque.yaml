rigflow: 1
blocks:
  bike: {type: bicycle_whipple}
  zero: {type: constant, value: 0}
wires:
  - zero.out -> bike.lean_torque
  - bike.lean -> bike.steer_torque
  - zero.out -> bike.drive_torque
simulation: {t_end: 1 s}
