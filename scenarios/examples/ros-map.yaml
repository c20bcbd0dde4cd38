# A ROS map_server map as the static map: scenarios/maps/office.yaml and its PGM (drawn for this
# repository). The lattice is the image's 48 x 28 pixels and the cell size is the map's
# resolution, 0.25 m. Unknown grey (map_saver's 205) counts as blocked, like the walls. The doors
# are one 0.25 m pixel wide, so the robot is a 0.2 m disc (radius 0.1 m) rather than the 0.22 m
# radius a ROS map gives by default, which no door would let through.
name: ros-map
description: >
  A robot crosses a ROS-format office map from the top-left room to the bottom-right one while a
  box patrols the corridor between the rooms.
seed: 3
dt_s: 0.1
max_steps: 600
cost: {connectivity: 8, metric: octile}
map: {ros: ../maps/office.yaml}
obstacles:
  - id: corridor-patrol
    type: waypoints
    shape: {box: [0.4, 0.4]}
    waypoints: {points_m: [[4.0, 3.6], [4.0, 4.4], [9.0, 4.4]], speed_mps: 0.8, mode: pingpong}
robot: {start: [3, 24], goal: [40, 3], radius_m: 0.1}
planner: {algorithm: astar}
output: {frames: events}
expect:
  outcome: reached
  collisions_max: 0
  replans_max: 5
  steps_max: 70
