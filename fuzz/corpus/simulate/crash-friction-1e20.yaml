name: friction-nan
lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: a, type: dynamic, shape: {circle: 0.4}, pose: {position_m: [3, 4]}, dynamic: {velocity_mps: [1, 0], friction: 1e20}}
  - {id: b, type: dynamic, shape: {circle: 0.4}, pose: {position_m: [5, 4]}, dynamic: {velocity_mps: [-1, 0], friction: 1e20}}
