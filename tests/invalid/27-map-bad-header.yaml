map: {file: maps/bad-header.map}
robot: {start: [0, 0], goal: [7, 7]}
