map: {image: maps/truncated-idat.png}
robot: {start: [0, 0], goal: [7, 7]}
