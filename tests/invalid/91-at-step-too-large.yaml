# A schedule entry's at_step has the same cap as max_steps.
lattice: {width: 8, height: 8}
robot: {start: [0, 0], goal: [7, 7]}
obstacles:
  - {id: late, type: static, shape: {circle: 0.5}, pose: {position_m: [4.5, 4.5]},
     schedule: [{at_step: 20000000, action: disappear}]}
