"""Shared fixtures: the source tree, the dmiasim binary, and small scenarios."""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("DMIASIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("DMIASIM_BINARY", "")
FIG7 = SOURCE_DIR / "scenarios" / "paper" / "fig7-crawler.yaml"
CRAWLER = SOURCE_DIR / "scenarios" / "examples" / "crawler.yaml"
INVALID = SOURCE_DIR / "tests" / "invalid"

MOVERS = SOURCE_DIR / "scenarios" / "examples" / "movers-replan.yaml"  # danger signals, replans

# A tiny open room as YAML text.
ROOM_YAML = """
name: py-room
seed: 1
max_steps: 100
lattice: {width: 10, height: 8}
robot: {start: [0, 0], goal: [9, 7]}
planner: {algorithm: astar}
output: {frames: none}
"""


@pytest.fixture
def fig7():
    return str(FIG7)


@pytest.fixture
def binary():
    if not BINARY or not os.path.exists(BINARY):
        pytest.skip("DMIASIM_BINARY is not set (run through ctest)")
    return BINARY

# A robot so slow that a run takes many seconds (1e7 steps of about 1 us): for Ctrl-C and threads.
SLOW_YAML = """
name: py-slow-room
seed: 1
max_steps: 10000000
lattice: {width: 10, height: 8}
robot: {start: [0, 0], goal: [9, 7], speed_mps: 0.00001}
planner: {algorithm: astar}
output: {frames: none}
"""


def drop_ms(x):
    """x without its wall-time fields (`*_ms` keys), which are the only ones that vary between runs."""
    if isinstance(x, dict):
        return {k: drop_ms(v) for k, v in x.items() if not k.endswith("_ms")}
    if isinstance(x, list):
        return [drop_ms(v) for v in x]
    return x
