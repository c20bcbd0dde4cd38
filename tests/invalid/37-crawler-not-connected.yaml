lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: w, type: crawler, crawler: {cells: [[3, 3], [4, 4]]}}
