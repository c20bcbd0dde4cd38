# A MovingAI .map file as the static map (scenarios/maps/arena-small.map, made for this
# repository), with one mover patrolling the gap in the first wall.
name: movingai-arena
description: >
  A 32 x 24 MovingAI-format arena with two walls, trees and a pond; a box patrols the gap the
  robot must take through the first wall.
seed: 5
dt_s: 0.1
max_steps: 500
cost: {connectivity: 8, metric: unit}
map: {file: ../maps/arena-small.map}
obstacles:
  - id: gap-guard
    type: waypoints
    shape: {box: [0.9, 0.9]}
    waypoints: {points_m: [[12.5, 2.5], [12.5, 6.5]], speed_mps: 1.5, mode: pingpong}
robot: {start: [2, 20], goal: [29, 2]}
planner: {algorithm: astar}
output: {frames: events}
expect:
  outcome: reached
  collisions_max: 2
  replans_max: 40
  steps_max: 120
