lattice: {width: 100000, height: 100000}
robot: {start: [0, 0], goal: [7, 7]}
