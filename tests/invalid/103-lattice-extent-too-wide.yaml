lattice: {width: 4096, height: 10, cell_m: 10000}
robot: {start: [0, 0], goal: [7, 7]}
