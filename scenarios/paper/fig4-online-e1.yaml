# Paper Fig. 4: on-line navigation in environment E1. Five obstacles are known from the start;
# at step 7 two of them jump onto the memory cell P^M (a danger signal, Definition 2), at steps 16
# and 23 two more land on the re-planned path; the robot replans from where it is each time.
# The paper gives no coordinates: the 30 x 30 lattice, the obstacles and the jumps are our own
# design after its description (start bottom-left, goal top-right, a compound criterion F).
name: fig4-online-e1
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
# The paper gives no R for this figure. With R = 4 fixed, the danger area of the first plan (a band
# of R - 1 cells either side of the straight line P_0^M) cannot get around the obstacles: measured
# 0 of 20 seeds reach the goal (every event infeasible). `widen: feasibility` doubles R only while
# no antibody is feasible (AIS-PP gets the same rule); docs/reproductions.md.
planner:
  algorithm: dmia
  dmia: {widen: feasibility}
  ais: {widen: feasibility}   # the same rule for the baseline
output: {frames: events}
# Margins for the randomised planner (dmia as written here), measured over seeds 1-20 on
# 2026-12-17: F 50..70, 45..52 steps, 3 danger replans every seed, no collision.
expect:
  outcome: reached
  collisions_max: 0
  replans_min: 3
  replans_max: 5
  danger_replans_min: 3
  f_max: 74
  steps_max: 57
  fallbacks_max: 0
