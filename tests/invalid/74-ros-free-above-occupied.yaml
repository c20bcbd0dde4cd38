map: {ros: maps/ros-bad-thresh.yaml}
robot: {start: [0, 0], goal: [7, 7]}
