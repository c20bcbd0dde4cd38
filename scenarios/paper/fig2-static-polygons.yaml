# Paper Fig. 2(a-d): the searching procedure on five polygonal obstacles, shortest path criterion.
# The paper gives no coordinates: these five polygons, the 30 x 30 lattice, start and goal are
# our own design after its description (five polygonal obstacles, green start, red goal).
# Static: one plan (the initial memory cell is the straight line start-goal, Fig. 2's P_0^M).
name: fig2-static-polygons
description: >
  Five static polygons between start and goal; DMIA-PP improves the straight-line memory cell into a shortest path (turns and clearance free).
seed: 1
dt_s: 0.1
max_steps: 200
cost: {connectivity: 8, metric: unit, w_distance: 1, w_turn: 0, w_clearance: 0}
lattice: {width: 30, height: 30, cell_m: 1.0}
obstacles:
  - id: P1
    type: static
    shape: {polygon: [[5, 8], [10, 6], [12, 11], [7, 13]]}
  - id: P2
    type: static
    shape: {polygon: [[14, 3], [20, 4], [17, 10]]}
  - id: P3
    type: static
    shape: {polygon: [[12, 13], [18, 12], [20, 18], [15, 21], [11, 18]]}
  - id: P4
    type: static
    shape: {polygon: [[3, 19], [9, 17], [10, 24], [5, 26]]}
  - id: P5
    type: static
    shape: {polygon: [[20, 22], [26, 19], [25, 25]]}
robot: {start: [2, 2], goal: [27, 27]}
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
# 34..38, 41..45 steps, no replan, no infeasible event.
expect:
  outcome: reached
  collisions_max: 0
  replans_max: 1
  f_max: 42
  steps_max: 50
  fallbacks_max: 0
  infeasible_max: 0
