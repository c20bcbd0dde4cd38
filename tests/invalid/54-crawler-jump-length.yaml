lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - id: w
    type: crawler
    crawler: {cells: [[1, 1], [1, 2]]}
    schedule: [{at_step: 5, action: jump, cells: [[4, 4]]}]
