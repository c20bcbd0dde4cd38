lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: b, type: dynamic, shape: {circle: 0.5}, dynamic: {restitution: -0.1}}
