# Element selection through subsystem ports: takes a 3-vector u, outputs y = 10 * u[1:3]
# (a 2-vector) and first = u[0].
rigflow: 1
name: pick
ports: {inputs: [u], outputs: [y, first]}
blocks:
  scale: {type: gain, k: 10}
wires:
  - u[1:3] -> scale.in
  - scale.out -> y
  - u[0] -> first
