rigflow: 1
blocks:
  u: {type: constant, value: [1, 2, 3]}
  y: {type: integrator, x0: [0, 0]}
wires:
  - u.out[2:4] -> y.in
