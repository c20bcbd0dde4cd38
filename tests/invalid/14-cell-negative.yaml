lattice: {width: 8, height: 8, cell_m: -0.5}
robot: {start: [0, 0], goal: [7, 7]}
