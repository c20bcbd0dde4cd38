map: {image: maps/empty.png}
robot: {start: [0, 0], goal: [7, 7]}
