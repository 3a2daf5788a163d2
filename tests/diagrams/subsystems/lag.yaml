# A first-order lag tau y' = u - y as a subsystem: input u, output y, parameter tau
# (default 1 s, each instance may pass its own).
rigflow: 1
name: lag
parameters:
  tau: 1 s
ports: {inputs: [u], outputs: [y]}
blocks:
  error: {type: sum, signs: "+-"}
  rate:  {type: gain, k: 1/tau}
  state: {type: integrator, x0: 0}
wires:
  - u -> error.in0
  - state.out -> error.in1
  - error.out -> rate.in
  - rate.out -> state.in
  - state.out -> y
