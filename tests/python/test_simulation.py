"""Stepping a simulation from Python: the lattice view, the robot, bodies, memory cell, danger, R."""
import gc
import json

import numpy as np
import pytest

import dmiasim
from conftest import CRAWLER, FIG7, MOVERS, ROOM_YAML


def make(path, planner=None, **over):
    return dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(path), over or None)), planner)


def test_lattice_is_a_live_view_without_copy():
    sim = make(CRAWLER, "astar")
    a = sim.lattice
    b = sim.lattice
    assert a.shape == (sim.model.height, sim.model.width) and a.dtype == np.uint8
    assert not a.flags.writeable and not a.flags.owndata
    assert np.shares_memory(a, b)  # both views of the simulation's own buffer
    with pytest.raises(ValueError):
        a[0, 0] = 1
    before = a.copy()
    changed = False
    for _ in range(40):
        sim.step()
        changed = changed or not np.array_equal(before, a)  # the same array object, updated in place
    assert changed, "the crawler moved, so the view must have changed"
    # Row 0 is the bottom row: the static map cells agree with the model's static_blocked.
    assert np.all(a[sim.model.static_blocked == 1] == 1)


def test_the_view_keeps_the_simulation_alive():
    sim = make(CRAWLER, "astar")
    for _ in range(5):
        sim.step()
    view = sim.lattice
    expected = view.copy()
    del sim
    gc.collect()
    garbage = [np.ones(4096, dtype=np.uint8) for _ in range(64)]  # reuse freed memory, if any was freed
    assert np.array_equal(view, expected)
    del garbage


def test_robot_bodies_memory_danger_and_R():
    sim = make(MOVERS, "astar", **{"planner.dmia.danger_radius": 6})
    assert sim.danger_radius == 6
    sim.start()
    robot = sim.robot
    assert robot["cell"] == robot["start"] == (1, 6) and robot["goal"] == (24, 6)
    assert robot["position_m"] == (1.5, 6.5)
    mem = sim.memory
    assert mem[0] == (1, 6) and mem[-1] == (24, 6)
    bodies = sim.bodies
    assert [b["id"] for b in bodies] == ["sweeper-a", "sweeper-b", "slider"]
    assert all(b["motion"] in ("waypoints", "velocity") for b in bodies)
    # Each body's own keys, as the effective scenario writes them under its obstacle.
    effective = sim.model.spec.to_dict()["obstacles"]
    for b, o in zip(bodies, effective):
        assert b["params"], b
        assert not {"id", "type", "shape", "pose", "schedule"} & set(b["params"])
        assert all(b["params"][k] == o[k] for k in b["params"])
    assert bodies[0]["params"]["waypoints"]["points_m"] == effective[0]["waypoints"]["points_m"]
    occ = sim.lattice
    for b in bodies:
        for (x, y) in b["cells"]:
            assert occ[y, x] == 1
    # Step until a danger signal: the event carries the danger points on the old memory cell and R.
    while sim.advance() and sim.danger_signals == 0:
        pass
    ev = [e for e in sim.events if e.trigger == "danger"][0]
    assert ev.danger.radius == 6
    assert ev.danger.points and all(p in ev.old_path for p in ev.danger.points)
    assert [ev.old_path[i] for i in ev.danger.path_indices] == ev.danger.points
    assert sim.replans >= 1


def test_run_returns_the_summary_and_matches_the_binary(binary, tmp_path):
    import subprocess
    out_cli = tmp_path / "cli"
    subprocess.run([binary, "run", str(MOVERS), "--out", str(out_cli), "--frames", "none", "-q"], check=True)
    sim = make(MOVERS)
    out_py = tmp_path / "py"
    summary = sim.run(out=str(out_py))
    cli = json.loads((out_cli / "summary.json").read_text())
    py = json.loads((out_py / "summary.json").read_text())
    assert summary == py
    for d in (cli, py):
        d.pop("planner_wall_ms")
    assert cli == py
    assert (out_cli / "events.jsonl").read_text().count("\n") == (out_py / "events.jsonl").read_text().count("\n")
    assert (out_cli / "trajectory.csv").read_text() == (out_py / "trajectory.csv").read_text()


def test_stepping_by_hand_gives_the_same_run_as_run():
    a = make(FIG7, "astar")
    while a.advance():
        pass
    b = make(FIG7, "astar")
    b.run()
    assert a.outcome == b.outcome == "reached"
    assert a.step_index == b.step_index and a.executed.total == b.executed.total
    with pytest.raises(RuntimeError):
        b.run()


def test_request_and_evaluate_at_a_moment():
    sim = make(FIG7, "astar")
    sim.start()
    req = sim.request()
    assert req.start == sim.robot["cell"] and req.goal == (31, 31)
    assert req.memory == sim.memory
    f = sim.evaluate(sim.memory)
    assert f.total == pytest.approx(req.evaluate(req.memory).total)
    assert f.total == pytest.approx(sim.events[0].result.cost.total)


def test_request_starts_where_the_loop_would_replan_between_two_centres():
    """Between two cell centres the loop replans from the cell ahead (it never turns back mid-cell):
    request() must start there too, with the memory cell cut at that start, the loop's danger
    points, and R only for a planner that reads it."""
    for planner, reads_r in (("astar", False), ("dmia", True)):
        sim = make(MOVERS, planner)
        sim.start()
        between = 0
        while sim.advance() and between < 5:
            req = sim.request()
            cell = sim.robot["cell"]
            assert req.memory and req.memory[0] == req.start and req.memory[-1] == req.goal
            assert req.danger.points == sim.danger.points
            assert req.danger.radius == (sim.danger_radius if reads_r else 0)
            if req.start != cell:  # the robot is on its way into req.start
                between += 1
                assert max(abs(req.start[0] - cell[0]), abs(req.start[1] - cell[1])) == 1
                assert sim.memory[0] == cell and sim.memory[1] == req.start
            assert req.copy().memory_infeasible == req.memory_infeasible is False
        assert between == 5, planner + ": the robot was never between two centres"


def test_text_scenario_simulates():
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_text(ROOM_YAML)))
    assert sim.run()["outcome"] == "reached"
    assert sim.planner_name == "astar"
