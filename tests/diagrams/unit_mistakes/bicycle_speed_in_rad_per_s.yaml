rigflow: 1
blocks:
  t: {type: constant, value: 0}
  bike: {type: bicycle_whipple, speed: 5 rad/s}
wires: [t.out -> bike.lean_torque, t.out -> bike.steer_torque, t.out -> bike.drive_torque]
simulation: {t_end: 1 s}
