rigflow: 1
blocks:
  plant: {type: tlip}
  u: {type: constant, value: 0}
wires:
  - u.out -> plant.V
log:
  - {plant.x: [rad, rad/s, rad, V]}
simulation: {t_end: 1 s}
