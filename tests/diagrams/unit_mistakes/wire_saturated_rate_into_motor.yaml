rigflow: 1
blocks:
  plant: {type: tlip}
  clip: {type: saturation, lower: -1 rad/s, upper: 1 rad/s}
wires:
  - plant.x[1] -> clip.in
  - clip.out -> plant.V
simulation: {t_end: 1 s}
