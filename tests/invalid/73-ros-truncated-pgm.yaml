map: {ros: maps/ros-truncated-pgm.yaml}
robot: {start: [0, 0], goal: [7, 7]}
