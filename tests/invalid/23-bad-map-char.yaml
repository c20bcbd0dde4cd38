map:
  rows:
    - "...."
    - "..x."
robot: {start: [0, 0], goal: [3, 0]}
