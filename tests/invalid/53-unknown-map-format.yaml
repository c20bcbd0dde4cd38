map: {file: maps/not-a-map.txt}
robot: {start: [0, 0], goal: [7, 7]}
