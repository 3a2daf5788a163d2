rigflow: 1
blocks:
  u: {type: constant, value: 1}
  y: {type: integrator, initial: [1, 2]}
wires: [u.out -> y.in]
