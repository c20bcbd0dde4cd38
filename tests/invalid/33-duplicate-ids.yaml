lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: box, shape: {box: [1, 1]}}
  - {id: disc, shape: {circle: 1}}
  - {id: box, shape: {circle: 1}}
