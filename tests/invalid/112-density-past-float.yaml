lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: heavy, type: dynamic, shape: {circle: 0.3}, pose: {position_m: [4, 4]}, dynamic: {density_kgpm2: 1e39}}
