map: {file: maps/bad-height.map}
robot: {start: [0, 0], goal: [7, 7]}
