rigflow: 1
name: limit_check
blocks:
  speed: {type: ramp}
  too_fast:
    type: relational
    operator: "=>"
    threshold: 2
wires:
  - speed.out -> too_fast.in
