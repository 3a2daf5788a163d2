rigflow: 1
blocks:
  u: {type: constant, value: [1, 2, 3]}
  y: {type: integrator}
wires:
  - u.out[2:1] -> y.in
