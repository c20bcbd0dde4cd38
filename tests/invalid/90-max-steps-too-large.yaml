# max_steps is capped at 10,000,000 (scenarios/README.md "Limits").
lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
max_steps: 10000001
