# The paper's algorithm-comparison set-up in small: a chain of eight squares (O1..O8) crawls
# randomly among static blocks, a square per step or not at all.
name: crawler
description: >
  A 20 x 20 map with static blocks and one crawler of 8 cells that moves with probability 0.5
  per step; the robot crosses from the bottom-left to the top-right corner.
seed: 3
dt_s: 0.1
max_steps: 300
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - "...................."
    - "...................."
    - "...##..........##..."
    - "...##..........##..."
    - "...................."
    - "........###........."
    - "........###........."
    - "...................."
    - "...................."
    - "...................."
    - "...................."
    - "...................."
    - "....##.............."
    - "....##.......###...."
    - ".............###...."
    - "...................."
    - "...................."
    - "...##..........##..."
    - "...##..........##..."
    - "...................."
obstacles:
  - id: O1-O8
    type: crawler
    crawler:
      cells: [[9, 10], [9, 9], [10, 9], [11, 9], [12, 9], [12, 10], [12, 11], [11, 11]]
      move_probability: 0.5
robot: {start: [0, 0], goal: [19, 19]}
planner: {algorithm: astar}
output: {frames: events}
expect:
  outcome: reached
  collisions_max: 2
  replans_max: 40
  steps_max: 80
