map:
  rows:
    - "...."
    - "..."
robot: {start: [0, 0], goal: [2, 0]}
