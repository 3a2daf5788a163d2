rigflow: 1
blocks:
  u: {type: step}
  y: {type: integrator}
wires: [u.out -> y.in]
simulation: {t_end: 5 s, dt_out: 10 mm}
