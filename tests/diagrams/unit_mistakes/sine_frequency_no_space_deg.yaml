rigflow: 1
blocks:
  u: {type: sine, frequency: 90deg}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
