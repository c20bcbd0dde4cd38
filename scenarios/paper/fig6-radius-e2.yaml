# Paper Fig. 6(b): run time of the optimisation against the danger radius R in environment E2.
# The same world as fig5-online-e2.yaml (our own design; the paper gives no coordinates); tools/reproduce-fig6
# runs it with planner.dmia.danger_radius = 1, 2, 4, 8, 16 and with AIS-PP, which has no R.
name: fig6-radius-e2
description: >
  E2: a long block along the bottom sends the robot up the left edge through (1, 7); two boxes
  close the row above the block at step 7, a bar rises across the way at step 16 and a box sits
  on the descent to the goal at step 22.
seed: 1
dt_s: 0.1
max_steps: 250
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 1, w_clearance: 1}
lattice: {width: 30, height: 24, cell_m: 1.0}
obstacles:
  - id: O1
    type: static
    shape: {box: [2, 4]}
    pose: {position_m: [6.0, 20.0]}
    schedule:
      - {at_step: 7, action: jump, pose: {position_m: [10.0, 9.0]}}
  - id: O2
    type: static
    shape: {box: [2, 4]}
    pose: {position_m: [12.0, 20.0]}
    schedule:
      - {at_step: 7, action: jump, pose: {position_m: [17.0, 9.0]}}
  - id: O3
    type: static
    shape: {box: [1.5, 9]}
    pose: {position_m: [27.0, 19.0]}
    schedule:
      - {at_step: 16, action: jump, pose: {position_m: [22.0, 11.5]}}
  - id: O4
    type: static
    shape: {box: [4, 1.5]}
    pose: {position_m: [5.0, 14.0]}
    schedule:
      - {at_step: 22, action: jump, pose: {position_m: [27.0, 5.0]}}
  - id: O5
    type: static  # a long block with a lip on the left: the robot climbs the corridor x = 1
    shape: {polygon: [[0, 0], [26, 0], [26, 7], [2, 7], [2, 1], [1, 1], [1, 9], [0, 9]]}
robot: {start: [1, 1], goal: [27, 2]}
planner:
  algorithm: dmia
  # R fixed (Fig. 6 varies R across runs, never within one): the paper's own example of a large R.
  # tools/reproduce-fig6 sweeps R over this file.
  dmia: {danger_radius: 16, widen: none}
output: {frames: events}
# Margins for the randomised planner (dmia as written here), measured over seeds 1-20 on
# 2026-12-23 (the cut confined to the danger area, walks that may leave it, memory kept): R = 16
# fixed: F 61..65, 51..56 steps, 2..3 danger replans, no infeasible event, no collision.
expect:
  outcome: reached
  collisions_max: 0
  replans_min: 2
  replans_max: 6
  danger_replans_min: 2
  f_max: 71
  steps_max: 62
  fallbacks_max: 0
  infeasible_max: 0
