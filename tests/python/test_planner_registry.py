"""The planner registry from Python: a registered planner named in a scenario file, its own
section handed to configure(), and the planner contract checked alike for every name."""
import numpy as np
import pytest

import dmiasim

ROOM = """
name: registry-room
max_steps: 80
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner:
  algorithm: py-configured
  py-configured: {depth: 3, mode: wide, weights: [1, 2.5], label: "7"}
output: {frames: none}
"""


PLAIN = """
lattice: {width: 12, height: 8}
robot: {start: [0, 0], goal: [11, 7]}
planner: {algorithm: astar}
"""


class Configured:
    name = "py-configured"

    def __init__(self):
        self.sections = []
        self.calls = 0

    def configure(self, section):
        self.sections.append(section)

    def solve(self, req):
        self.calls += 1
        return dmiasim.plan_exact(req)


class Exact:
    name = "py-exact"

    def solve(self, req):
        return dmiasim.plan_exact(req)


def test_a_registered_planner_is_named_in_the_file_and_gets_its_section():
    with pytest.raises(dmiasim.InputError, match="planner.py-configured: unknown key"):
        dmiasim.load_scenario_text(ROOM, "room.yaml", ".")  # not registered yet
    p = Configured()
    dmiasim.register_planner(p.name, p)
    try:
        spec = dmiasim.load_scenario_text(ROOM, "room.yaml", ".", {"planner.py-configured.depth": 5})
        assert spec.planner == "py-configured"
        summary = dmiasim.Simulation(dmiasim.compile(spec)).run()
        assert summary["planner"] == "py-configured"
        assert summary["outcome"] == "reached"
        assert p.sections == [{"depth": 5, "mode": "wide", "weights": [1, 2.5], "label": "7"}]
        assert p.calls >= 1
    finally:
        assert dmiasim.unregister_planner("py-configured")


def test_a_section_for_a_planner_without_configure_is_refused_when_the_run_is_made():
    class NoConfigure(Exact):
        name = "py-configured"

    dmiasim.register_planner("py-configured", NoConfigure())
    try:
        spec = dmiasim.load_scenario_text(ROOM, "room.yaml", ".")
        with pytest.raises(RuntimeError, match=r"planner.py-configured \(room.yaml:8:\d+\).*configure"):
            dmiasim.Simulation(dmiasim.compile(spec))
    finally:
        dmiasim.unregister_planner("py-configured")


@pytest.fixture(scope="module")
def every_name():
    dmiasim.register_planner("py-exact", Exact())
    yield dmiasim.planner_names()
    dmiasim.unregister_planner("py-exact")


def room(wall_gap=None):
    occ = np.zeros((8, 12), dtype=np.uint8)
    if wall_gap is not None:
        occ[:, 6] = 1
        if wall_gap >= 0:
            occ[wall_gap, 6] = 0
    return occ


def test_every_planner_keeps_the_contract(every_name):
    assert "py-exact" in every_name and "dmia" in every_name
    spec = dmiasim.load_scenario_text(PLAIN, "plain.yaml", ".")
    for name in every_name:
        occ = room()
        occ[7, 11] = 1
        assert dmiasim.make_planner(name, spec, seed=1).solve(
            dmiasim.PlanRequest(occ, (0, 0), (11, 7))).status == "invalid_goal", name
        one = dmiasim.make_planner(name, spec, seed=1).solve(dmiasim.PlanRequest(room(), (3, 4), (3, 4)))
        assert one.status == "exact" and [tuple(c) for c in one.path] == [(3, 4)], name
        walled = dmiasim.make_planner(name, spec, seed=1).solve(dmiasim.PlanRequest(room(-1), (0, 0), (11, 7)))
        assert not walled.has_path, (name, walled.status)
        req = dmiasim.PlanRequest(room(5), (0, 0), (11, 7))
        r = dmiasim.make_planner(name, spec, seed=1).solve(req)
        assert r.has_path, (name, r.status)
        assert tuple(r.path[0]) == (0, 0) and tuple(r.path[-1]) == (11, 7)
        assert req.check(r.path) == "ok", name
        assert r.cost.total == pytest.approx(req.evaluate(r.path).total), name
