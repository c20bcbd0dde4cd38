lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
cost: {w_distance: 1e308, w_turn: 1e308}
