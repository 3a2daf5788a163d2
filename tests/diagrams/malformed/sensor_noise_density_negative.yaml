rigflow: 1
name: sensor_noise_density_negative
blocks:
  rate: {type: sine, frequency: 1}
  gyro: {type: rate_gyro_input, scale: 0.001, range: 10, period: 1 ms, noise_density: -0.01}
wires: [rate.out -> gyro.rate]
