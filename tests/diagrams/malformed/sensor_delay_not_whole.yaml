rigflow: 1
name: sensor_delay_not_whole
blocks:
  rate: {type: sine, frequency: 1}
  gyro: {type: rate_gyro_input, scale: 0.001, range: 10, period: 1 ms, delay: 1.5}
wires: [rate.out -> gyro.rate]
