rigflow: 1
blocks:
  a: {type: constant, value: 1}
  b: {type: constant, value: 2}
  y: {type: integrator}
wires:
  - a.out -> y.in
  - b.out -> y.in
