# Sweep throughput benchmark (bench/sweep_scaling.sh): runs of 2 s of the momentum-balancing
# pendulum from random post-push states well inside its region of attraction, so every run
# does the same kind of work. The script sets `samples` (10,000 by default).
rigflow_sweep: 1
diagram: ../../diagrams/tlip_momentum.yaml
t_end: 2 s
design: random
samples: 10000
seed: 7
variables:
  d_theta1: {uniform: {low: -0.01, high: 0.01}}
  d_rate1:  {uniform: {low: -0.05, high: 0.05}}
set:
  plant.initial: [0.135607 + d_theta1, d_rate1, -20 deg, 0]
metrics:
  theta1_end: {final: "plant.x[0]"}
  peak_rate:  {max_abs: "plant.x[1]"}
  events:     {events: all}
