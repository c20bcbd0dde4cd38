map: {image: maps/bad-maxval.pgm}
robot: {start: [0, 0], goal: [7, 7]}
