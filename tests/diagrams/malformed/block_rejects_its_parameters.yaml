rigflow: 1
blocks:
  u: {type: constant, value: 1}
  y: {type: integrator, lower: 1, upper: -1}
wires: [u.out -> y.in]
