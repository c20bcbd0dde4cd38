lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: dust, type: dynamic, shape: {box: [1e-300, 1e-300]}, pose: {position_m: [4, 4]}}
