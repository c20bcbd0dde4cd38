map: {file: maps/garbage.map}
robot: {start: [0, 0], goal: [7, 7]}
