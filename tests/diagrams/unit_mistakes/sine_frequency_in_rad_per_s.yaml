rigflow: 1
blocks:
  u: {type: sine, frequency: 10 rad/s}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 1 s}
