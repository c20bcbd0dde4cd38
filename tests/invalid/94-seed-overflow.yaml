# Larger than any 64-bit integer.
lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
seed: 99999999999999999999999
