rigflow: 1
blocks:
  plant: {type: tlip}
  gyro: {type: rate_gyro_input, scale: 1e-3 rad/s, range: 10 rad/s, period: 1 ms}
  u: {type: constant, value: 0}
wires:
  - u.out -> plant.V
  - plant.x[0] -> gyro.rate
simulation: {t_end: 1 s}
