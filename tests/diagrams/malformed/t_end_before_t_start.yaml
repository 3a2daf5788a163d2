rigflow: 1
blocks:
  u: {type: constant, value: 1}
simulation:
  t_start: 2 s
  t_end: 1 s
