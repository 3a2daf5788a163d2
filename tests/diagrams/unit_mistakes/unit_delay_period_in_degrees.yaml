rigflow: 1
blocks:
  u: {type: constant, value: 1}
  d: {type: unit_delay, period: 10 deg}
wires: [u.out -> d.in]
simulation: {t_end: 1 s}
