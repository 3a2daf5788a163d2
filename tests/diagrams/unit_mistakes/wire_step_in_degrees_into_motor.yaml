rigflow: 1
parameters:
  push: 5 deg
blocks:
  kick: {type: step, time: 0.1 s, after: push}
  plant: {type: tlip}
wires:
  - kick.out -> plant.V
simulation: {t_end: 1 s}
