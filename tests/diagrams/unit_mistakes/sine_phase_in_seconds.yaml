rigflow: 1
blocks:
  u: {type: sine, phase: 1 s}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
