lattice: {width: 100, height: 100}
robot: {start: [0, 0], goal: [9, 9]}
cost: {w_distance: 1e27}
