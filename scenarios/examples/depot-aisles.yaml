# nav2's depot map (nav2_bringup, 604 x 307 cells of 0.05 m) with a robot of nav2's size (radius
# 0.25 m) driving from the open hall into the shelf block while boxes and a crawler move in the
# aisles between the shelves. The map is read in place from ../shared/data/ros-maps next to the
# repository (scenarios/README.md, "Real maps"); elsewhere give `--set map.ros=DIR/depot.yaml`.
# Start and goal are map-frame metres (origin [0, 0, 0]); obstacle positions are lattice metres.
name: depot-aisles
description: >
  A 0.25 m robot crosses nav2's depot hall into the shelf block while a box patrols an aisle, a
  second box runs along the gap between the two shelf rows and a crawler wanders in another aisle.
seed: 4
dt_s: 0.1
max_steps: 2000
cost: {connectivity: 8, metric: octile}
map: {ros: ../../../shared/data/ros-maps/depot.yaml}
obstacles:
  - id: aisle-box
    type: waypoints
    shape: {box: [0.6, 0.6]}
    waypoints: {points_m: [[16.85, 2.0], [16.85, 7.0]], speed_mps: 0.4, mode: pingpong}
  - id: row-gap-box
    type: waypoints
    shape: {box: [0.5, 0.4]}
    waypoints: {points_m: [[15.0, 4.25], [28.0, 4.25]], speed_mps: 0.5, mode: pingpong}
  - id: aisle-crawler
    type: crawler
    crawler:
      cells: [[448, 60], [448, 61], [448, 62], [448, 63], [448, 64], [448, 65]]
      move_probability: 0.7
robot: {start_m: [3.0, 7.5], goal_m: [28.75, 4.25], radius_m: 0.25, speed_mps: 0.75}
planner: {algorithm: astar}
output: {frames: events, frame_width_px: 900}
