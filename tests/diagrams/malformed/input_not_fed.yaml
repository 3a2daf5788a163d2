rigflow: 1
blocks:
  u: {type: constant, value: 1}
  error: {type: sum, signs: "+-"}
  y: {type: integrator}
wires:
  - u.out -> error.in0
  - error.out -> y.in
