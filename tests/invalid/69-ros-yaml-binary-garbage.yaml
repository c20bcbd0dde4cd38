map: {ros: maps/ros-garbage.yaml}
robot: {start: [0, 0], goal: [7, 7]}
