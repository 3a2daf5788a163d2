rigflow: 1
blocks:
  u: {type: constant, value: 1}
  y: {type: integrator}
wires:
  - u.out => y.in
