map:
  rows:
    - "..."
    - ".#."
    - "..."
robot: {start: [0, 0], goal: [1, 1]}
