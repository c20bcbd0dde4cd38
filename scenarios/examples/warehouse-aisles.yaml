# nav2's warehouse map (nav2_bringup, 1006 x 1674 cells of 0.03 m) as a nav2 user has it, with a
# robot of nav2's size (radius 0.25 m) crossing it from the foot of the first aisle to the far
# corner while boxes patrol the aisles and a crawler wanders in one. The map is read in place from
# ../shared/data/ros-maps next to the repository (see scenarios/README.md, "Real maps"); from a
# test or another checkout give `--set map.ros=DIR/warehouse.yaml`. Start and goal are map-frame
# metres (the map's origin is [-15.1, -25, 0]); obstacle positions are lattice metres, from the
# lattice's lower-left corner, like every obstacle's.
name: warehouse-aisles
description: >
  A 0.25 m robot drives up the first aisle of nav2's warehouse map and on to the top-right corner
  while two boxes patrol the aisles, one crosses the hall above the racks and a crawler wanders
  in the first aisle.
seed: 5
dt_s: 0.1
max_steps: 3000
cost: {connectivity: 8, metric: octile}
map: {ros: ../../../shared/data/ros-maps/warehouse.yaml}
obstacles:
  - id: aisle1-box
    type: waypoints
    shape: {box: [0.8, 0.6]}
    waypoints: {points_m: [[9.2, 19.5], [9.2, 4.0]], speed_mps: 0.5, mode: pingpong}
  - id: aisle2-box
    type: waypoints
    shape: {box: [0.6, 0.6]}
    waypoints: {points_m: [[17.2, 5.0], [17.2, 19.0]], speed_mps: 0.6, mode: pingpong}
  - id: hall-crossing
    type: waypoints
    shape: {box: [1.0, 0.7]}
    waypoints: {points_m: [[2.0, 27.0], [26.0, 27.0]], speed_mps: 0.7, mode: pingpong}
  - id: aisle1-crawler
    type: crawler
    crawler:
      cells: [[330, 400], [330, 401], [330, 402], [330, 403], [330, 404], [330, 405], [330, 406], [330, 407],
              [330, 408], [330, 409], [330, 410], [330, 411]]
      move_probability: 0.8
robot: {start_m: [-5.5, -20.2], goal_m: [13.1, 23.0], radius_m: 0.25, speed_mps: 0.9}
planner: {algorithm: astar}
output: {frames: events, frame_width_px: 700}
