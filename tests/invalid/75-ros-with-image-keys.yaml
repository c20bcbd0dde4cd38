map: {ros: maps/ros-truncated-pgm.yaml, occupied_thresh: 0.5}
robot: {start: [0, 0], goal: [7, 7]}
