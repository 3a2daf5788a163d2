rigflow: 1
name: sensor_bias_drift_negative
blocks:
  rate: {type: sine, frequency: 1}
  encoder: {type: encoder_input, counts_per_revolution: 4096, period: 1 ms, bias_drift: -1e-4}
wires: [rate.out -> encoder.angle]
