map: {image: maps/plain-short.pgm}
robot: {start: [0, 0], goal: [7, 7]}
