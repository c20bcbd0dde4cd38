map: {file: maps/bom.map}
robot: {start: [0, 0], goal: [3, 3]}
