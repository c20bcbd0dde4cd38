# Ids are unique over all obstacles, whatever their type.
lattice: {width: 12, height: 12}
robot: {start: [0, 0], goal: [11, 11]}
obstacles:
  - {id: o1, type: static, shape: {box: [1, 1]}, pose: {position_m: [5, 5]}}
  - {id: o1, type: crawler, crawler: {cells: [[2, 8], [3, 8]]}}
