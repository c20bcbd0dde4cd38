map: {image: maps/empty.pgm}
robot: {start: [0, 0], goal: [7, 7]}
