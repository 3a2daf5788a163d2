rigflow: 1
name: kalman_measurement_delay_negative
blocks:
  u: {type: constant, value: [0]}
  y: {type: constant, value: [0]}
  estimator: {type: kalman_filter, period: 0.01, Ad: [[1]], Bd: [[0.01]], C: [[1]], Qn: [1e-4], Rn: 1e-2,
              measurement_delay: -2}
wires: [u.out -> estimator.u, y.out -> estimator.y]
