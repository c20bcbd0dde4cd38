# The demo scenario: a static map, one exact plan, no replanning.
name: static-map
description: >
  A 24 x 16 room with two walls and a pillar; the robot plans once with A* (the optimum of F)
  and drives to the goal.
seed: 1
dt_s: 0.1
max_steps: 200
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 1, w_clearance: 1}
map:
  rows:
    - "........................"
    - "........................"
    - "......#.........#......."
    - "......#.........#......."
    - "......#.........#......."
    - "......#.........#......."
    - "......#....##...#......."
    - "......#....##...#......."
    - "......#.........#......."
    - "......#.........#......."
    - "......#................."
    - "......#................."
    - "......#................."
    - "................#......."
    - "................#......."
    - "................#......."
robot: {start: [1, 1], goal: [22, 14]}
planner: {algorithm: astar}
output: {frames: events}
expect:
  outcome: reached
  collisions_max: 0
  replans_max: 0
  steps_max: 60
  f_max: 45
