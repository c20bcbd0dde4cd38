map: {image: maps/garbage-after-sig.png}
robot: {start: [0, 0], goal: [7, 7]}
