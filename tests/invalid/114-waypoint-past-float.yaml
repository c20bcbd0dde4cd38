lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: w, type: waypoints, shape: {circle: 0.3}, waypoints: {points_m: [[1, 1], [1e39, 1]]}}
