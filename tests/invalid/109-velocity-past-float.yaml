lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: fast, type: velocity, shape: {circle: 0.3}, pose: {position_m: [4, 4]}, velocity_mps: [1e39, 0]}
