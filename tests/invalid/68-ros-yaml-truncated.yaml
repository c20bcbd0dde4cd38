map: {ros: maps/ros-truncated.yaml}
robot: {start: [0, 0], goal: [7, 7]}
