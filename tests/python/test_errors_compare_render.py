"""A Python exception inside a planner, compare with a Python planner, and frames."""
import json

import numpy as np
import pytest

import dmiasim
from conftest import FIG7, MOVERS


class FailsOnCall:
    """Plans with A* and raises at its n-th call."""

    def __init__(self, n, name="fails"):
        self.n, self.name, self.calls = n, name, 0

    def solve(self, req):
        self.calls += 1
        if self.calls == self.n:
            raise ZeroDivisionError(f"call {self.calls} divides by zero")
        return dmiasim.plan_exact(req)


def test_an_exception_ends_the_run_and_keeps_the_outputs(tmp_path):
    p = FailsOnCall(3)
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(MOVERS))), p)
    out = tmp_path / "run"
    with pytest.raises(ZeroDivisionError, match="call 3 divides by zero"):
        sim.run(out=str(out))
    assert sim.done and sim.outcome == "planner_error"
    assert "planner 'fails' raised at step" in sim.error and "ZeroDivisionError: call 3 divides by zero" in sim.error
    summary = json.loads((out / "summary.json").read_text())
    assert summary["outcome"] == "planner_error" and summary["error"] == sim.error
    events = (out / "events.jsonl").read_text().splitlines()
    # the two events before the failing one (streamed to events.jsonl; a run that writes outputs
    # keeps only the last event in memory)
    assert len(events) == 2
    rows = (out / "trajectory.csv").read_text().splitlines()
    assert len(rows) >= 2 and rows[0].startswith("step,")
    assert not sim.advance()  # over


def test_an_exception_while_stepping_by_hand():
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(MOVERS))), FailsOnCall(1))
    with pytest.raises(ZeroDivisionError):
        sim.step()
    assert sim.outcome == "planner_error" and not sim.advance()


def test_a_bad_return_value_is_a_planner_error():
    class Bad:
        name = "bad"

        def solve(self, req):
            return 42

    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7))), Bad())
    with pytest.raises(dmiasim.PlannerError, match="returned a int"):
        sim.run()
    assert sim.outcome == "planner_error"


def test_compare_with_a_python_planner_sits_beside_the_builtins():
    py = FailsOnCall(10**9, name="py-exact")
    res = dmiasim.compare(str(FIG7), planners=["dmia", "astar", py], seeds=range(1, 3))
    assert [r.planner for r in res.rows] == ["dmia", "astar", "py-exact"]
    astar, mine = res.row("astar"), res.row("py-exact")
    # The same obstacle motion and the same F*: exact paths give F/F* = 1 like A*.
    assert mine.runs == 2 and mine.events == astar.events and mine.ratio_events == astar.ratio_events
    assert mine.ratio_mean == pytest.approx(1.0) and mine.f == pytest.approx(astar.f)
    assert "py-exact" in res.table() and "py-exact" in res.csv()
    d = res.to_dict()
    assert [r["planner"] for r in d["runs"]] == ["dmia", "astar", "py-exact"] * 2
    assert "py-exact" not in dmiasim.planner_names()  # registered for the call only


def test_compare_stops_at_a_planner_exception():
    with pytest.raises(ZeroDivisionError):
        dmiasim.compare(str(FIG7), planners=["astar", FailsOnCall(2)], seeds=[1, 2, 3])
    assert "fails" not in dmiasim.planner_names()


def test_compare_rejects_bad_lists():
    with pytest.raises(ValueError):
        dmiasim.compare(str(FIG7), planners=["astar", "astar"], seeds=[1])
    with pytest.raises(dmiasim.InputError):
        dmiasim.compare(str(FIG7), planners=["astar"], seeds="3-1")


@pytest.mark.skipif(not dmiasim.HAVE_RENDER, reason="this build has no renderer")
def test_frames_as_arrays_and_png(tmp_path):
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(FIG7))), "astar")
    sim.start()
    r = dmiasim.Renderer(sim, width_px=320)
    img = r.render(sim, event=0)
    assert img.shape == (r.height_px, 320, 3) and img.dtype == np.uint8
    assert r.height_px > 320  # the lattice is square; the text strip is below it
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 4  # background, obstacles, path, robot...
    for _ in range(10):
        sim.step()
    later = r.render(sim)
    assert not np.array_equal(img, later)
    png = tmp_path / "f.png"
    dmiasim.write_png(sim, str(png), width_px=320)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(IndexError):
        r.render(sim, event=99)


def test_compare_releases_the_gil_while_cxx_runs():
    # Another Python thread runs while compare's C++ runs: its counter advances between two
    # progress calls. Were the GIL held during a run, this thread could not run until it returned.
    import threading
    counter = [0]
    seen = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    t = threading.Thread(target=count)
    t.start()
    try:
        dmiasim.compare(str(FIG7), planners=["dmia"], seeds=[1, 2, 3],
                        progress=lambda done, total: seen.append(counter[0]))
    finally:
        stop.set()
        t.join()
    assert len(seen) == 3
    assert seen[-1] - seen[0] > 1000
