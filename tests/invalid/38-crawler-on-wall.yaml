map:
  rows:
    - "...."
    - ".##."
    - "...."
robot: {start: [0, 0], goal: [3, 2]}
obstacles:
  - {id: w, type: crawler, crawler: {cells: [[0, 1], [1, 1]]}}
