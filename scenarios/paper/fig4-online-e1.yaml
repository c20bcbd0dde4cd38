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
# The paper gives no R for this figure: R = 4 (the default) fixed, as the paper fixes R per run.
# Under the old reading of Definition 4 (cells outside the danger area never change) no seed
# reached the goal with R = 4 and these files widened R (`widen: feasibility`); with the cut
# confined and the stretch free to leave the area (the default) no widening is needed, and
# neither planner widens (docs/reproductions.md).
planner:
  algorithm: dmia
  dmia: {widen: none}
  ais: {widen: none}
output: {frames: events}
# Margins for the randomised planner (dmia as written here), measured over seeds 1-20 on
# 2026-12-23 (the cut confined to the danger area, walks that may leave it, memory kept): F
# 48..57, 45..47 steps, 3 danger replans every seed, no infeasible event, no collision.
expect:
  outcome: reached
  collisions_max: 0
  replans_min: 3
  replans_max: 5
  danger_replans_min: 3
  f_max: 63
  steps_max: 52
  fallbacks_max: 0
  infeasible_max: 0
