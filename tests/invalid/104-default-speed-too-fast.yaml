lattice: {width: 8, height: 8, cell_m: 1000}
dt_s: 0.0001
robot: {start: [0, 0], goal: [7, 7]}
