lattice: {width: 8, height: 8}
robot: {start: [8, 3], goal: [7, 7]}
