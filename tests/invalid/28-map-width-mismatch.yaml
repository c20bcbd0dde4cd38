lattice: {width: 5}
map: {file: maps/tiny.map}
robot: {start: [0, 0], goal: [1, 0]}
