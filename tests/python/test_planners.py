"""Every built-in planner on a request, F for any path, and Python planners in the loop."""
import json

import numpy as np
import pytest

import dmiasim
from conftest import FIG7, MOVERS


def fig7_request():
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7))), "astar")
    return sim.request()


def test_every_builtin_planner_answers_a_request():
    req = fig7_request()
    optimum = dmiasim.plan_exact(req)
    assert optimum.status == "exact"
    spec = dmiasim.load_scenario_file(str(FIG7))
    for name in ["dmia", "dmia-repair", "ais", "astar", "dstar-lite"]:
        assert name in dmiasim.planner_names()
        p = dmiasim.make_planner(name, spec, seed=3)
        assert p.name == name
        r = p.solve(req)
        assert r.has_path, (name, r)
        assert r.path[0] == req.start and r.path[-1] == req.goal
        assert req.check(r.path) == "ok"
        # The result's cost is F of its path on the request's lattice, >= the optimum.
        assert r.cost.total == pytest.approx(req.evaluate(r.path).total)
        assert r.cost.total >= optimum.cost.total - 1e-9
        assert r.wall_ms > 0
    assert dmiasim.make_planner("astar").solve(req).cost.total == pytest.approx(optimum.cost.total)


def test_evaluate_any_path_on_an_array():
    occ = np.zeros((5, 6), dtype=np.uint8)
    occ[2, 3] = 1  # cell (3, 2)
    cost = dmiasim.CostModel(connectivity=8, metric="unit")
    path = [(0, 0), (1, 1), (2, 1), (3, 1), (4, 1)]
    f = dmiasim.evaluate(cost, occ, path)
    # 4 moves, one turn, and (2,1) (3,1) (4,1) next to the obstacle at (3, 2).
    assert (f.distance, f.turns, f.clearance, f.total) == (4.0, 1, 3, 8.0)
    assert dmiasim.check_path(cost, occ, path) == "ok"
    assert dmiasim.check_path(cost, occ, [(0, 0), (2, 2)]) == "not contiguous"
    req = dmiasim.PlanRequest(occ, (0, 0), (5, 4), cost)
    assert req.evaluate(path).total == f.total
    assert dmiasim.plan_exact(req).status == "exact"


class PassThroughAStar:
    """A Python planner returning the module's A* result: the loop must not tell it from astar."""
    name = "py-astar"

    def __init__(self):
        self.astar = dmiasim.make_planner("astar")
        self.calls = 0
        self.seeds = []

    def reset(self, seed):
        self.seeds.append(seed)

    def solve(self, request):
        self.calls += 1
        return self.astar.solve(request)


def run_to_dir(planner, tmp_path, name):
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(MOVERS))), planner)
    sim.run(out=str(tmp_path / name))
    return sim, [json.loads(line) for line in (tmp_path / name / "events.jsonl").read_text().splitlines()]


def test_a_python_planner_is_used_at_every_event_as_a_builtin_is(tmp_path):
    py = PassThroughAStar()
    sim_py, ev_py = run_to_dir(py, tmp_path, "py")
    sim_c, ev_c = run_to_dir("astar", tmp_path, "c")
    assert py.calls == len(ev_py) == len(ev_c) > 1
    assert py.seeds == [7]  # reset(seed) once, before the run, with the scenario's seed
    for a, b in zip(ev_py, ev_c):
        assert a["planner"] == "py-astar" and b["planner"] == "astar"
        for k in ("step", "trigger", "start", "danger_points", "path", "cost", "status"):
            assert a[k] == b[k], k
    assert sim_py.summary()["executed"] == sim_c.summary()["executed"]
    assert sim_py.summary()["planner"] == "py-astar"


def test_paths_lists_arrays_and_none():
    class Lists:
        name = "lists"

        def solve(self, req):
            return [tuple(c) for c in dmiasim.plan_exact(req).path]

    class Arrays:
        name = "arrays"

        def solve(self, req):
            return np.array(dmiasim.plan_exact(req).path, dtype=np.int64)

    for p in (Lists(), Arrays()):
        sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7))), p)
        assert sim.run()["outcome"] == "reached"
        assert sim.events[0].result.status == "approximate"  # a bare path is not claimed exact

    class Nothing:
        name = "nothing"

        def solve(self, req):
            return None

    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7), {"max_steps": 5})), Nothing())
    assert sim.run()["outcome"] == "no_path"
    assert [e.trigger for e in sim.events] == ["initial"] + ["blocked"] * 5


def test_an_invalid_path_is_infeasible_and_never_driven():
    class Cheat:
        name = "cheat"

        def solve(self, req):  # straight through whatever is in the way, and a made-up F
            n = max(req.goal[0] - req.start[0], req.goal[1] - req.start[1])
            path = [(req.start[0] + i, req.start[1] + i) for i in range(n + 1)]
            return dmiasim.PlanResult(path, status="exact")

    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7), {"max_steps": 3})), Cheat())
    summary = sim.run()
    assert all(e.result.status == "infeasible" for e in sim.events)
    assert sim.robot["cell"] == (0, 0) and summary["executed"]["cells"] == 1
    # It held on infeasible answers until max_steps while a path existed: its own outcome.
    assert summary["outcome"] == "infeasible"


def test_a_kept_request_cannot_be_read_after_its_event():
    kept = []

    class Keeper:
        name = "keeper"

        def solve(self, req):
            kept.append(req)
            kept.append(req.copy())
            return dmiasim.plan_exact(req)

    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7))), Keeper())
    sim.start()
    with pytest.raises(RuntimeError, match="copy"):
        kept[0].start
    assert kept[1].start == (0, 0) and kept[1].occupancy.shape == (32, 32)


def test_registered_python_planner_by_name():
    dmiasim.register_planner("py-astar-reg", PassThroughAStar())
    try:
        assert "py-astar-reg" in dmiasim.planner_names()
        spec = dmiasim.load_scenario_file(str(FIG7), {"planner.algorithm": "py-astar-reg"})
        assert spec.planner == "py-astar-reg"
        sim = dmiasim.Simulation(dmiasim.compile(spec))
        assert sim.run()["planner"] == "py-astar-reg"
        with pytest.raises(ValueError):
            dmiasim.register_planner("astar", PassThroughAStar())  # a built-in name
        with pytest.raises(ValueError):
            dmiasim.register_planner("a,b", PassThroughAStar())
    finally:
        assert dmiasim.unregister_planner("py-astar-reg")
    assert "py-astar-reg" not in dmiasim.planner_names()
    with pytest.raises(dmiasim.InputError):  # the loader knows only the built-in names
        dmiasim.load_scenario_file(str(FIG7), {"planner.algorithm": "py-astar-reg"})


def test_planner_parameters_are_the_registry_schemas():
    # The keys of planner.dmia and planner.ais as their registry entries state them; the defaults
    # are what the effective scenario writes for a file that leaves the sections out.
    yaml = "lattice: {width: 6, height: 4}\nrobot: {start: [0, 0], goal: [5, 3]}\n"
    effective = dmiasim.load_scenario_text(yaml, file_name="p.yaml").to_dict()["planner"]
    for section in ("dmia", "ais"):
        keys = dmiasim.planner_parameters(section)
        assert keys, section
        assert sorted(k["name"] for k in keys) == sorted(effective[section]), section
        for k in keys:
            assert effective[section][k["name"]] == k["default"], (section, k["name"])
            assert k["help"], (section, k["name"])
    radius = next(k for k in dmiasim.planner_parameters("dmia") if k["name"] == "danger_radius")
    assert radius["type"] == "integer" and radius["range"][0] == 1 and radius["unit"] == "cells"
    assert dmiasim.planner_parameters("astar") is None
    assert dmiasim.planner_parameters("no-such-planner") is None
