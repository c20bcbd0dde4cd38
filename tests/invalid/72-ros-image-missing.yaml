map: {ros: maps/ros-missing-image.yaml}
robot: {start: [0, 0], goal: [7, 7]}
