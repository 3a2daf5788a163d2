rigflow: 1
name: analog_input_bits_out_of_range
blocks:
  rate: {type: sine, frequency: 1}
  adc: {type: analog_input, scale: 0.001, bits: 32, period: 1 ms}
wires: [rate.out -> adc.in]
