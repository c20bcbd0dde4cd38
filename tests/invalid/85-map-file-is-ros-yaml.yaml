map: {file: maps/ros-missing-key.yaml}
robot: {start: [0, 0], goal: [7, 7]}
