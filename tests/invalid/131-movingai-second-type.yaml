map: {file: maps/second-type.map}
robot: {start: [0, 0], goal: [3, 3]}
