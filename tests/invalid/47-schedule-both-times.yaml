lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - id: a
    shape: {circle: 1}
    schedule:
      - {at_step: 3, at_s: 0.3, action: appear}
