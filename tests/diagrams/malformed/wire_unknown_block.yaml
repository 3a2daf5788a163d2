rigflow: 1
blocks:
  source: {type: constant, value: 1}
  y: {type: integrator}
wires:
  - sourse.out -> y.in
