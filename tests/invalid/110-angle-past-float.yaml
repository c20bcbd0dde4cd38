lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: spun, type: static, shape: {box: [1, 1]}, pose: {position_m: [4, 4], angle_deg: 1e39}}
