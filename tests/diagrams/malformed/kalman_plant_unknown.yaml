rigflow: 1
name: kalman_plant_unknown
blocks:
  estimator: {type: kalman_filter, period: 0.01, plant: pendulum, C: [[1, 0]], Qn: [1, 1], Rn: 1}
  plant: {type: state_space, A: [[0, 1], [-1, 0]], B: [[0], [1]], C: [[1, 0]]}
  u: {type: constant, value: [0]}
wires: [u.out -> plant.in, u.out -> estimator.u, plant.out -> estimator.y]
