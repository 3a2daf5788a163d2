rigflow: 1
name: gyro_bias_outside_range
blocks:
  rate: {type: sine, frequency: 1}
  gyro: {type: rate_gyro_input, scale: 0.001, range: 10, period: 1 ms, bias: 2048}
wires: [rate.out -> gyro.rate]
