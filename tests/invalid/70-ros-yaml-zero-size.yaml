map: {ros: maps/ros-empty.yaml}
robot: {start: [0, 0], goal: [7, 7]}
