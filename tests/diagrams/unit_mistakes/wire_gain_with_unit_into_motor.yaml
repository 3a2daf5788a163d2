rigflow: 1
blocks:
  plant: {type: tlip}
  k: {type: gain, k: 2 V/s}
wires:
  - plant.x[0] -> k.in
  - k.out -> plant.V
simulation: {t_end: 1 s}
