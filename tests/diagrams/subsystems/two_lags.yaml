# Two lags in series, each from lag.yaml: a subsystem made of subsystems (nesting).
# Parameters: first, second (the two time constants).
rigflow: 1
name: two_lags
parameters:
  first: 1 s
  second: 1 s
ports: {inputs: [u], outputs: [y, middle]}
blocks:
  a: {type: subsystem, file: lag.yaml, parameters: {tau: first}}
  b: {type: subsystem, file: lag.yaml, parameters: {tau: second}}
wires:
  - u -> a.u
  - a.y -> b.u
  - b.y -> y
  - a.y -> middle
