# Paper Fig. 3a: optimal criterion 'shortest path'.
# The paper gives no coordinates: these five polygons, the 30 x 30 lattice, start and goal are
# our own design after its description (five polygonal obstacles, green start, red goal).
# Static: one plan (the initial memory cell is the straight line start-goal, Fig. 2's P_0^M).
name: fig3a-shortest
description: >
  Criterion shortest path: only the distance term of F counts.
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
planner: {algorithm: dmia}
output: {frames: events}
# Margins for the randomised planner: over seeds 1-20 DMIA-PP finds F = 34 (the optimum) every time,
# 41..46 steps; f_max leaves 2 for a worse local optimum.
expect:
  outcome: reached
  collisions_max: 0
  replans_max: 0
  f_max: 36
