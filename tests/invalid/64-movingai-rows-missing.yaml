map: {file: maps/rows-missing.map}
robot: {start: [0, 0], goal: [7, 7]}
