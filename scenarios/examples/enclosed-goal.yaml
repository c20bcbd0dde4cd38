# The goal is walled in by the static map: no obstacle can ever open the ring, so the run ends
# before the first step with outcome no_path and says why (summary.json's outcome_reason: the
# goal's region has 9 cells, the start's 76); the planner is not asked and max_steps never matters.
name: enclosed-goal
description: >
  A goal cell inside a closed ring of walls; no path can ever exist, so the run ends at step 0.
seed: 1
dt_s: 0.1
max_steps: 10000000
cost: {connectivity: 8, metric: unit}
map:
  rows:
    - "............"
    - "......#####."
    - "......#...#."
    - "......#...#."
    - "......#...#."
    - "......#####."
    - "............"
    - "............"
robot: {start: [1, 1], goal: [8, 4]}
planner: {algorithm: astar}
output: {frames: none}
expect:
  outcome: no_path
  collisions_max: 0
  replans_max: 0
  steps_max: 0
