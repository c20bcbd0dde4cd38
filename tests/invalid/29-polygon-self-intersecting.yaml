lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: bow, shape: {polygon: [[0, 0], [2, 2], [2, 0], [0, 2]]}, pose: {position_m: [3, 3]}}
