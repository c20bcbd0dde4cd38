lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: spin, type: velocity, shape: {box: [1, 1]}, pose: {position_m: [4, 4]}, angular_velocity_dps: 1e300}
