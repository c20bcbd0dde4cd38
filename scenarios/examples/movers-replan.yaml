# Kinematic movers sweep across the robot's row: each time one lands on the memory cell P^M a
# danger signal (Definition 2) makes the robot replan from where it is.
name: movers-replan
description: >
  Two boxes ping-pong across the corridor the robot takes and a third one slides in later;
  every crossing of the planned path is a danger signal and a replan.
seed: 7
dt_s: 0.1
max_steps: 400
cost: {connectivity: 8, metric: unit}
lattice: {width: 26, height: 13, cell_m: 1.0}
obstacles:
  - id: sweeper-a
    type: waypoints
    shape: {box: [1.6, 1.6]}
    waypoints: {points_m: [[8.0, 1.5], [8.0, 11.5]], speed_mps: 2.5, mode: pingpong}
  - id: sweeper-b
    type: waypoints
    shape: {box: [1.6, 1.6]}
    waypoints: {points_m: [[16.0, 11.5], [16.0, 1.5]], speed_mps: 2.0, mode: pingpong}
  - id: slider
    type: velocity
    shape: {box: [3.0, 0.8]}
    pose: {position_m: [21.0, 12.0]}
    velocity_mps: [0.0, -0.8]
robot: {start: [1, 6], goal: [24, 6], speed_mps: 5.0}
planner: {algorithm: astar}
output: {frames: events}
# Measured over seeds 1-20 (dmiasim compare --planners dmia,ais,astar --seeds 1-20, stochastic
# DMIA-PP): every planner replans in 20/20 seeds (motion is kinematic, only the randomised planners
# vary): astar 3 replans, 69 steps, F 40; dmia 1..5 replans, 51..75 steps, F 36..52; ais 1..4,
# 51..70, F 32..47; at most 2 collisions.
expect:
  outcome: reached
  replans_min: 1
  replans_max: 6
  collisions_max: 3
  f_max: 60
  steps_max: 90
