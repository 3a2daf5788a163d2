rigflow: 1
name: kalman_turn_with_a_state_fixed
blocks:
  estimator: {type: kalman_filter, period: 1 ms, plant: bike, fix: {turn_radius: 5 m, forward_speed: 6 m/s, lean: 0.5}, C: [[0, 1, 0, 0]], Qn: [1, 1, 1, 1], Rn: 1}
  bike: {type: bicycle_whipple, speed: 6}
  zero: {type: constant, value: 0}
  torques: {type: constant, value: [0, 0]}
wires: [zero.out -> bike.lean_torque, zero.out -> bike.steer_torque, zero.out -> bike.drive_torque,
        torques.out -> estimator.u, bike.steer -> estimator.y]
