# Dynamic Box2D bodies bounce off the walls and each other while the robot crosses the room.
name: bouncing
description: >
  Three balls and a box bounce elastically inside a walled 22 x 16 room; the robot crosses it
  diagonally and replans whenever one lands on its path.
seed: 11
dt_s: 0.05
max_steps: 600
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - "######################"
    - "#....................#"
    - "#....................#"
    - "#....................#"
    - "#.......#####........#"
    - "#....................#"
    - "#....................#"
    - "#....................#"
    - "#....................#"
    - "#....................#"
    - "#.............#......#"
    - "#.............#......#"
    - "#....................#"
    - "#....................#"
    - "#....................#"
    - "######################"
obstacles:
  - id: ball-1
    type: dynamic
    shape: {circle: 0.7}
    pose: {position_m: [6.0, 8.0]}
    dynamic: {velocity_mps: [3.0, 2.0]}
  - id: ball-2
    type: dynamic
    shape: {circle: 0.5}
    pose: {position_m: [15.0, 4.0]}
    dynamic: {velocity_mps: [-2.5, 3.0]}
  - id: ball-3
    type: dynamic
    shape: {circle: 0.6}
    pose: {position_m: [11.0, 13.0]}
    dynamic: {velocity_mps: [2.0, -2.5]}
  - id: crate
    type: dynamic
    shape: {box: [1.2, 1.2]}
    pose: {position_m: [17.0, 9.0], angle_deg: 20}
    dynamic: {velocity_mps: [-1.5, -2.0], angular_velocity_dps: 45}
robot: {start: [1, 1], goal: [20, 14], speed_mps: 10.0}
planner: {algorithm: astar}
output: {frames: events}
# Measured over seeds 1-20 (dmiasim compare --planners dmia,ais,astar --seeds 1-20, stochastic
# DMIA-PP): astar (this file's planner) replans in 20/20 seeds: 1 replan, 52 steps, F 29; dmia in
# 16/20 (0..8 replans, 49..68 steps, F 29..41), ais in 17/20 (0..8, 49..66, F 29..38); no collisions.
expect:
  outcome: reached
  replans_min: 1
  replans_max: 12
  collisions_max: 1
  f_max: 50
  steps_max: 90
