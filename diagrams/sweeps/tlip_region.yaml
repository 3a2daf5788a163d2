# yaml-language-server: $schema=../../docs/schema/sweep.schema.json
# The pendulum's region of attraction under the momentum LQR with the saturating gyro
# (paper 000, Fig. 4 loop): post-push states, theta1 and theta1' off the equilibrium with the
# waist at its trim (theta2 = -20 deg, theta2' = 0). Each run says whether the nonlinear
# simulation balances (every state within 1e-3 of the equilibrium from t = 8 s on; the slowest
# closed-loop pole is -1.2/s) and whether
# the state satisfies the paper's switching condition, equation (19):
#   63.5|x1| + 10.2|x2| + 24.9|x3| + 4.7|x4| < 1.86 rad/s     (x3 = x4 = 0 here).
# The condition would be sufficient if no state inside it failed; the share of balancing states
# outside it says how conservative it is. tests/diagrams/tlip_region_test.cc runs this file and
# asserts: every state below 0.9 of the bound balances; the few failures inside (above 0.9 of
# it) clip the gyro; many balancing states lie outside. Strict sufficiency is asserted for the
# linearised loop with its own coefficients (docs/pendulum.md).
rigflow_sweep: 1
diagram: ../tlip_momentum.yaml
t_end: 10 s
variables:
  d_theta1: {grid: {from: -0.04, to: 0.04, count: 21}}
  d_rate1:  {grid: {from: -0.4, to: 0.4, count: 21}}
set:
  plant.initial: [0.135607 + d_theta1, d_rate1, -20 deg, 0]
metrics:
  balanced: {settled: plant.x, target: [0.135607, 0, -0.3490658503988659, 0], band: 1e-3, by: 8}
  peak_rate: {max_abs: "plant.x[1]"}
  inside_eq19: {value: "63.5*abs(d_theta1) + 10.2*abs(d_rate1) < 1.86"}
