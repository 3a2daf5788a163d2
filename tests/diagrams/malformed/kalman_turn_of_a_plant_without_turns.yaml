rigflow: 1
name: kalman_turn_of_a_plant_without_turns
blocks:
  estimator: {type: kalman_filter, period: 0.01, plant: plant, fix: {turn_radius: 5, forward_speed: 6}, C: [[1, 0]], Qn: [1, 1], Rn: 1}
  plant: {type: state_space, A: [[0, 1], [-1, 0]], B: [[0], [1]], C: [[1, 0]]}
  u: {type: constant, value: [0, 0]}
  v: {type: constant, value: [0]}
wires: [v.out -> plant.in, u.out -> estimator.u, plant.out -> estimator.y]
