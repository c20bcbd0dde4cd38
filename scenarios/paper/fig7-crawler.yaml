# Paper Fig. 7 and Table 1: the algorithm comparison. Static obstacles are black squares; the
# dynamic obstacle O1..O8 is a chain of eight squares that, at every discrete step, crawls one
# square forward or stays (probability 0.5 each); start (green) bottom-left, goal (red) top-right.
# Unit metric and every weight 1, as in Table 1 (distance + direction changes + obstacles).
# The paper gives no coordinates: this 32 x 32 layout and the crawlers' first cells are our own.
# Departure from the figure (docs/reproductions.md): three crawlers, each the paper's
# O1..O8 (8 squares, move probability 0.5), straddle the diagonal at (4..11, 8), (12..19, 18) and
# (20..27, 23), and the robot drives at 2 m/s (0.2 cells per step). With the paper's single
# crawler a run saw 0.2 (A*) to 0.5 (DMIA-PP) danger replans, so Table 1 compared first plans;
# now every planner sees 3 or more per run (seeds 1-20), and the replans decide the table.
# tools/reproduce-table1 runs it 20 times for DMIA-PP and AIS-PP at equal evaluations.
name: fig7-crawler
description: >
  A 32 x 32 field of black squares with three 8-square crawlers (each like O1..O8) wandering
  across the diagonal; the robot crosses from the bottom-left to the top-right corner.
seed: 1
dt_s: 0.1
max_steps: 600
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
  - id: C1
    type: crawler
    crawler:
      cells: [[4, 8], [5, 8], [6, 8], [7, 8], [8, 8], [9, 8], [10, 8], [11, 8]]
      move_probability: 0.5
  - id: C2
    type: crawler
    crawler:
      cells: [[12, 18], [13, 18], [14, 18], [15, 18], [16, 18], [17, 18], [18, 18], [19, 18]]
      move_probability: 0.5
  - id: C3
    type: crawler
    crawler:
      cells: [[20, 23], [21, 23], [22, 23], [23, 23], [24, 23], [25, 23], [26, 23], [27, 23]]
      move_probability: 0.5
robot: {start: [0, 0], goal: [31, 31], speed_mps: 2.0}
planner: {algorithm: dmia}
output: {frames: events}
# Margins for the randomised planner (dmia as written here), measured over seeds 1-20 on
# 2026-12-23 (the cut confined to the danger area, walks that may leave it, memory kept): reached
# 20 of 20, F 51..129, <= 5 collisions (crawlers walk into the robot), 240..537 steps, 0
# fallbacks, no infeasible event, 0..20 danger replans.
expect:
  outcome: reached
  collisions_max: 6
  f_max: 140
  steps_max: 580
  fallbacks_max: 0
  infeasible_max: 0
