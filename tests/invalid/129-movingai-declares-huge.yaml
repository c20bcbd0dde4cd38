map: {file: maps/declares-huge.map}
robot: {start: [0, 0], goal: [3, 3]}
