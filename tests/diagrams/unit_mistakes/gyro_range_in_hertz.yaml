rigflow: 1
blocks:
  c: {type: constant, value: 0}
  gyro: {type: rate_gyro_input, scale: 0.01 rad/s, range: 5 Hz, period: 1 ms}
wires: [c.out -> gyro.rate]
simulation: {t_end: 1 s}
