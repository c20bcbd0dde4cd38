lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: tri, type: static, shape: {polygon: [[0, 0], [1e39, 0], [0, 1]]}}
