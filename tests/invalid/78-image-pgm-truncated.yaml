map: {image: maps/truncated.pgm}
robot: {start: [0, 0], goal: [7, 7]}
