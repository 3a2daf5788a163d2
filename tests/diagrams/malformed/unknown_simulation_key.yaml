rigflow: 1
blocks:
  u: {type: constant, value: 1}
simulation:
  t_stop: 1 s
