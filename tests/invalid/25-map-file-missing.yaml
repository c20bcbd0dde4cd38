map: {file: maps/no-such.map}
robot: {start: [0, 0], goal: [7, 7]}
