map: {file: maps/second-height.map}
robot: {start: [0, 0], goal: [3, 3]}
