# Paper Fig. 7 and Table 1: the algorithm comparison. Static obstacles are black squares; the
# dynamic obstacle O1..O8 is a chain of eight squares that, at every discrete step, crawls one
# square forward or stays (probability 0.5 each); start (green) bottom-left, goal (red) top-right.
# Unit metric and every weight 1, as in Table 1 (distance + direction changes + obstacles).
# The paper gives no coordinates: this 32 x 32 layout and the crawler's first cells are our own.
# tools/reproduce-table1 runs it 20 times for DMIA-PP and AIS-PP at equal time.
name: fig7-crawler
description: >
  A 32 x 32 field of black squares with one 8-square crawler (O1..O8) wandering through the
  middle; the robot crosses from the bottom-left to the top-right corner.
seed: 1
dt_s: 0.1
max_steps: 400
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 1, w_clearance: 1}
map:
  rows:
    - "................................"
    - "...........##..................."
    - "...........##...............##.."
    - "..##........................##.."
    - "..##...............##..........."
    - "...................##..........."
    - ".......##................##....."
    - ".......##....##..#.......##....."
    - ".............##..#.............."
    - "........###......#.............."
    - "........###......#...##........."
    - "........###......#...##........."
    - "...##..........................."
    - "...##....##....................."
    - ".........##....##.........##...."
    - "...............##.........##...."
    - "..............###..............."
    - "..............###..............."
    - "..............###...##.........."
    - ".....##.............##.........."
    - ".....##.....##.................."
    - "............##........###...##.."
    - "......................###...##.."
    - "......................###......."
    - ".....#####......................"
    - "................##.............."
    - "....##..........##.....##......."
    - "....##....##...........##......."
    - "..........##...................."
    - "................................"
    - "................................"
    - "................................"
obstacles:
  - id: O1-O8
    type: crawler
    crawler:
      cells: [[9, 13], [10, 13], [11, 13], [11, 14], [11, 15], [10, 15], [9, 15], [8, 15]]
      move_probability: 0.5
robot: {start: [0, 0], goal: [31, 31], speed_mps: 3.0}
planner: {algorithm: dmia}
output: {frames: events}
# Margins for the randomised planner, from seeds 1-20: F 45..61, 0..6 replans, <= 3 collisions (the crawler walks into the robot), 156..206 steps.
expect:
  outcome: reached
  collisions_max: 4
  replans_min: 0
  replans_max: 10
  f_max: 70
  steps_max: 250
