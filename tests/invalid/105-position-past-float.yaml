lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: far, type: static, shape: {circle: 0.5}, pose: {position_m: [1e39, 4]}}
