map: {image: maps/bad-crc.png}
robot: {start: [0, 0], goal: [7, 7]}
