rigflow: 1
blocks:
  controller: {type: constant, value: 2 rad/s}
  plant: {type: tlip}
wires:
  - controller.out -> plant.V
simulation: {t_end: 1 s}
