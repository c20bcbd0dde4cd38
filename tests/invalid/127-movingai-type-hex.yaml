map: {file: maps/type-hex.map}
robot: {start: [0, 0], goal: [3, 3]}
