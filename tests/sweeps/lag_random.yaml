# Random and Latin-hypercube designs over the lag's time constant.
rigflow_sweep: 1
diagram: ../../diagrams/first_order_lag.yaml
t_end: 1 s
design: latin_hypercube
samples: 20
seed: 7
variables:
  tau: {uniform: {low: 0.2, high: 0.8}}
set:
  tau: tau
metrics:
  y_final: {final: "y.out[0]"}
