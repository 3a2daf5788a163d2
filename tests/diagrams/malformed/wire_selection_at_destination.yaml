rigflow: 1
blocks:
  u: {type: constant, value: 1}
  y: {type: integrator, x0: [0, 0]}
wires:
  - u.out -> y.in[0]
