lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: big, type: static, shape: {box: [1e39, 1]}}
