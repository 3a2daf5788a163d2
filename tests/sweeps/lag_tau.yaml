# A grid over the lag's time constant and step height; the final value has a closed form.
rigflow_sweep: 1
diagram: ../../diagrams/first_order_lag.yaml
t_end: 1 s
variables:
  tau:    {grid: {from: 0.1, to: 1.0, count: 10}}
  height: {list: [1, -2]}
set:
  tau: tau
  u.after: height
metrics:
  y_final:  {final: "y.out[0]"}
  y_peak:   {max_abs: y.out}
  settled:  {settled: y.out, target: height, band: 0.05, by: 0.9}
  events:   {events: all}
