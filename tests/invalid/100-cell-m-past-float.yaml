lattice: {width: 8, height: 8, cell_m: 1e39}
robot: {start: [0, 0], goal: [7, 7]}
