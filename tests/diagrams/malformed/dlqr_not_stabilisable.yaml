rigflow: 1
name: dlqr_not_stabilisable
blocks:
  controller: {type: dlqr, period: 0.1, Ad: [[1.2, 0], [0, 0.5]], Bd: [[0], [1]], Q: [1, 1], R: 1}
  state: {type: constant, value: [0, 0]}
wires: [state.out -> controller.x]
