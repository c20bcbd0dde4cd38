lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
planner:
  dmia: {danger_radius: 10, splice_radius: 5}
