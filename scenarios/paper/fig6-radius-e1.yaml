# Paper Fig. 6(a): run time of the optimisation against the danger radius R in environment E1.
# The same world as fig4-online-e1.yaml (our own design; the paper gives no coordinates); tools/reproduce-fig6
# runs it with planner.dmia.danger_radius = 1, 2, 4, 8, 16 and with AIS-PP, which has no R.
name: fig6-radius-e1
description: >
  E1: five box and polygon obstacles; two jump onto the diagonal path at step 7, a bar across the
  way at step 16 and another before the goal at step 23.
seed: 1
dt_s: 0.1
max_steps: 200
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 1, w_clearance: 1}
lattice: {width: 30, height: 30, cell_m: 1.0}
obstacles:
  - id: O1
    type: static
    shape: {box: [3, 3]}
    pose: {position_m: [5.5, 22.5]}
    schedule:
      - {at_step: 7, action: jump, pose: {position_m: [12.5, 12.5]}}
  - id: O2
    type: static
    shape: {box: [3, 3]}
    pose: {position_m: [22.5, 5.5]}
    schedule:
      - {at_step: 7, action: jump, pose: {position_m: [16.5, 16.5]}}
  - id: O3
    type: static
    shape: {box: [9, 1.5]}
    pose: {position_m: [5.0, 27.0]}
    schedule:
      - {at_step: 16, action: jump, pose: {position_m: [20.5, 20.5], angle_deg: -45}}
  - id: O4
    type: static
    shape: {box: [6, 1.5]}
    pose: {position_m: [25.0, 2.0]}
    schedule:
      - {at_step: 23, action: jump, pose: {position_m: [25.5, 25.5], angle_deg: -45}}
  - id: O5
    type: static
    shape: {polygon: [[20, 9], [26, 10], [23, 14]]}
robot: {start: [1, 1], goal: [28, 28]}
planner:
  algorithm: dmia
  # R fixed (Fig. 6 varies R across runs, never within one): the paper's own example of a large R.
  # tools/reproduce-fig6 sweeps R over this file.
  dmia: {danger_radius: 16, widen: none}
output: {frames: events}
# Margins for the randomised planner (dmia as written here), measured over seeds 1-20 on
# 2026-12-23 (the cut confined to the danger area, walks that may leave it, memory kept): R = 16
# fixed: F 47..54, 45 steps, 3 danger replans, no infeasible event, no collision (R = 4 fixed, the
# defaults: 20 of 20 reach, see docs/reproductions.md).
expect:
  outcome: reached
  collisions_max: 0
  replans_min: 2
  replans_max: 5
  danger_replans_min: 2
  f_max: 59
  steps_max: 50
  fallbacks_max: 0
  infeasible_max: 0
