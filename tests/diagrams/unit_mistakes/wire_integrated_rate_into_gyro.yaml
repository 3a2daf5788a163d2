rigflow: 1
blocks:
  plant: {type: tlip}
  u: {type: constant, value: 0}
  integral: {type: integrator}
  gyro: {type: rate_gyro_input, scale: 1e-3 rad/s, range: 10 rad/s, period: 1 ms}
wires:
  - u.out -> plant.V
  - plant.x[1] -> integral.in
  - integral.out -> gyro.rate
simulation: {t_end: 1 s}
