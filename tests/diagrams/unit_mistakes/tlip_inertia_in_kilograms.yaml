rigflow: 1
blocks:
  v: {type: constant, value: 0}
  plant: {type: tlip, J1: 0.01 kg}
wires: [v.out -> plant.V]
simulation: {t_end: 1 s}
