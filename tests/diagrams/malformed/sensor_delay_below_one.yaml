rigflow: 1
name: sensor_delay_below_one
blocks:
  rate: {type: sine, frequency: 1}
  gyro: {type: rate_gyro_input, scale: 0.001, range: 10, period: 1 ms, delay: 0}
wires: [rate.out -> gyro.rate]
