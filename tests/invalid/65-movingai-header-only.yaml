map: {file: maps/header-only.map}
robot: {start: [0, 0], goal: [7, 7]}
