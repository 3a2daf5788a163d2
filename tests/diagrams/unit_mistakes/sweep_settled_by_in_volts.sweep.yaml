rigflow_sweep: 1
diagram: sweep_target.yaml
variables:
  T: {list: [0.1, 0.2]}
set:
  tau: T
metrics:
  ok: {settled: y.out, target: 1, band: 0.01, by: 8 V}
