# 4096 x 4097 = 16,781,312 cells: one row over the 16,777,216-cell limit.
lattice: {width: 4096, height: 4097}
robot: {start: [0, 0], goal: [7, 7]}
