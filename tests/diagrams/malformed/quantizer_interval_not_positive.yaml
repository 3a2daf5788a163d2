rigflow: 1
name: coarse_encoder
blocks:
  angle: {type: sine}
  encoder: {type: quantizer, interval: -0.01}
wires:
  - angle.out -> encoder.in
