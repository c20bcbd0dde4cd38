map: {image: maps/plain-declares-huge.pgm}
robot: {start: [0, 0], goal: [3, 3]}
