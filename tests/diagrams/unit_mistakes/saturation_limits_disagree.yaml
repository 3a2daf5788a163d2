rigflow: 1
blocks:
  u: {type: constant, value: 0}
  s: {type: saturation, lower: -3 s, upper: 5 m/s}
wires: [u.out -> s.in]
simulation: {t_end: 1 s}
