rigflow: 1
name: bicycle_lean_stop_outside_range
blocks:
  zero: {type: constant, value: 0}
  bike: {type: bicycle_whipple, speed: 5, lean_stop: 100 deg}
wires: [zero.out -> bike.lean_torque, zero.out -> bike.steer_torque, zero.out -> bike.drive_torque]
