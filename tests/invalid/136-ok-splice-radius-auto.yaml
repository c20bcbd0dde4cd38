lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
planner:
  algorithm: dmia-repair
  dmia: {splice_radius: auto}
