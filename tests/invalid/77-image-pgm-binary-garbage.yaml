map: {image: maps/garbage.pgm}
robot: {start: [0, 0], goal: [7, 7]}
