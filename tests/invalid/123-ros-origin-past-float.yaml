map: {ros: maps/ros-huge-origin.yaml}
robot: {start: [0, 0], goal: [7, 7]}
