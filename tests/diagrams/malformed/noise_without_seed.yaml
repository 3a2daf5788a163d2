rigflow: 1
name: noise_without_seed
blocks:
  w: {type: noise, power: 0.1, period: 0.01}
