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
