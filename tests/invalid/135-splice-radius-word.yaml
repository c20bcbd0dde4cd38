lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
planner:
  dmia: {splice_radius: wider}
