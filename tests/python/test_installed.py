"""Run by install/python_venv (tests/install/python_venv_test.py) from a venv made by the README's
command: the package comes from the venv's site-packages and runs a shipped scenario to `reached`
from a folder outside the source tree. Skipped (said so) when run against the build tree."""
import os
import sys

import pytest

import dmiasim

VENV = os.environ.get("DMIASIM_EXPECT_INSTALLED", "")


@pytest.mark.skipif(not VENV, reason="DMIASIM_EXPECT_INSTALLED is not set: this run imports the build tree")
def test_the_installed_package_runs_fig7(tmp_path, monkeypatch):
    assert os.path.realpath(sys.prefix) == os.path.realpath(VENV)
    assert os.path.realpath(dmiasim.__file__).startswith(os.path.realpath(VENV) + os.sep)
    monkeypatch.chdir(tmp_path)
    sim = dmiasim.Simulation(dmiasim.scenario_path("paper/fig7-crawler.yaml"))
    obs, info = sim.reset()
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = sim.step()
    assert sim.outcome == "reached" and terminated
