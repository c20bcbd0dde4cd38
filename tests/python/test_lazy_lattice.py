"""The loop rasterises a moved body late when no cell it reads is near it; the module asks
Simulation::state() after every call into the loop, which rasterises the deferred bodies, so the
live view sim.lattice held across advance() is as current as step()'s observation."""
import numpy as np

import dmiasim

# The robot creeps along the bottom row while balls and a box bounce round the room above it:
# most steps leave bodies for later.
YAML = """
name: py-lazy
seed: 3
dt_s: 0.05
max_steps: 300
lattice: {width: 30, height: 20}
obstacles:
""" + "".join(
    f"  - {{id: d{i}, type: dynamic, shape: {{circle: {0.4 + 0.1 * (i % 4)}}}, pose: {{position_m: [{3 + 3 * i}, {9 + i % 3 * 3}]}},"
    f" dynamic: {{velocity_mps: [{1.5 + 0.3 * i}, {-1.2 + 0.4 * (i % 5)}]}}}}\n" for i in range(8)) + """  - {id: box, type: dynamic, shape: {box: [1.6, 0.7]}, pose: {position_m: [15, 16]}, dynamic: {velocity_mps: [-2.1, 0.9], angular_velocity_dps: 60}}
robot: {start: [0, 0], goal: [29, 0], speed_mps: 0.5}
planner: {algorithm: astar}
output: {frames: none}
"""


def test_a_held_lattice_view_follows_advance_as_step_sees_it():
    model = dmiasim.compile(dmiasim.load_scenario_text(YAML))
    held = dmiasim.Simulation(model, "astar")
    held.reset(seed=3)
    view = held.lattice  # live: never asked for again below
    ref = dmiasim.Simulation(model, "astar")
    ref.reset(seed=3)
    start = np.array(view)
    steps = moved = 0
    while True:
        more = held.advance()
        obs, _, terminated, truncated, _ = ref.step()
        steps += 1
        assert np.array_equal(view, obs["lattice"]), f"step {steps}"
        moved += not np.array_equal(view, start)
        if not more or terminated or truncated:
            break
    assert steps > 100 and moved > steps // 2  # the bodies did move over the cells
