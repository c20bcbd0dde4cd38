# The goal is walled in: every plan is no_path, the robot waits and replans each step
# (trigger "blocked") and the run ends at max_steps with outcome no_path, never hanging.
name: enclosed-goal
description: >
  A goal cell inside a closed ring of walls; no path exists, so the run must end cleanly.
seed: 1
dt_s: 0.1
max_steps: 40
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
  replans_min: 40
  replans_max: 40
  steps_max: 40
