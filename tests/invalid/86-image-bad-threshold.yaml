map: {image: maps/free8.pgm, occupied_thresh: 1.5}
robot: {start: [0, 0], goal: [7, 7]}
