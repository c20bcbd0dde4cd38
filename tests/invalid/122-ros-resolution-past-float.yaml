map: {ros: maps/ros-huge-resolution.yaml}
robot: {start: [0, 0], goal: [7, 7]}
