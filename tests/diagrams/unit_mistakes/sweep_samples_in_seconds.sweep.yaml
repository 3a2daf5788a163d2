rigflow_sweep: 1
diagram: sweep_target.yaml
variables:
  T: {uniform: {low: 0.1 s, high: 1 s}}
design: random
samples: 10 s
set:
  tau: T
metrics:
  last: {final: y.out}
