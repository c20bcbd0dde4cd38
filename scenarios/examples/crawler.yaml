# The paper's crawling 8-square obstacle O1..O8 in small, where it must cross the robot's way: a
# channel of three columns runs across a five-row corridor, and the crawler lives in the channel,
# crawling ten squares per second (moves_per_s: the pace stays when dt_s changes; at dt_s 0.1 it is
# a square every step), into the corridor and back out, so the robot's planned path is crossed
# again and again.
name: crawler
description: >
  A 24 x 13 map: a corridor five cells high from left to right, crossed in the middle by a
  channel three cells wide; the crawler (8 cells, 10 squares per second) wanders in the channel and
  the corridor while the robot crosses the corridor at 0.4 cells per step.
seed: 3
dt_s: 0.1
max_steps: 400
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - "###########...##########"
    - "###########...##########"
    - "###########...##########"
    - "###########...##########"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "........................"
    - "###########...##########"
    - "###########...##########"
    - "###########...##########"
    - "###########...##########"
obstacles:
  - id: O1-O8
    type: crawler
    crawler:
      cells: [[12, 6], [12, 7], [12, 8], [12, 9], [12, 10], [12, 11], [12, 12], [11, 12]]
      moves_per_s: 10
robot: {start: [0, 6], goal: [23, 6], speed_mps: 4.0}
planner: {algorithm: dmia}
output: {frames: events}
# Measured over seeds 1-20 after the stochastic DMIA-PP landed (dmiasim compare --planners
# dmia,ais,astar --seeds 1-20): replans in 20/20 seeds for dmia, 19/20 for ais and astar; dmia 1..66
# replans, <= 3 collisions (the crawler runs into the robot), 60..159 steps, F 27..64; every
# planner reached the goal in every seed (max 159 steps, F 64, 4 collisions over all three).
expect:
  outcome: reached
  replans_min: 1
  replans_max: 90
  collisions_max: 6
  f_max: 75
  steps_max: 190
