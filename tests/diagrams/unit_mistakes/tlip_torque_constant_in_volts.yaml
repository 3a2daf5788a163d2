rigflow: 1
blocks:
  v: {type: constant, value: 0}
  plant: {type: tlip, Kt: 0.5 V}
wires: [v.out -> plant.V]
simulation: {t_end: 1 s}
