rigflow: 1
blocks:
  v: {type: constant, value: 0}
  plant: {type: tlip, m1: 2 m}
wires: [v.out -> plant.V]
simulation: {t_end: 1 s}
