"""Hostile use: one Simulation from two threads, re-entrant calls from a planner, Ctrl-C in run()
and compare(), occupancy of every dtype, value objects checked as the loader checks them, planner
results checked, registry conflicts, and errors that name the argument and the rule."""
import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
import warnings

import numpy as np
import pytest

import dmiasim
from conftest import FIG7, MOVERS, ROOM_YAML, SLOW_YAML, SOURCE_DIR


def slow_sim(planner=None):
    return dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_text(SLOW_YAML)), planner)


# ---- threads and re-entrancy ---------------------------------------------------------------------
class Gate:
    """A planner that plans with A* and, at its second call, waits until released."""
    name = "gate"

    def __init__(self):
        self.inside = threading.Event()
        self.release = threading.Event()
        self.calls = 0

    def solve(self, req):
        self.calls += 1
        if self.calls == 2:
            self.inside.set()
            self.release.wait(30)
        return dmiasim.plan_exact(req)


def test_a_second_thread_is_refused_while_one_steps():
    gate = Gate()
    sim = dmiasim.Simulation(str(MOVERS), gate)
    result = {}
    t = threading.Thread(target=lambda: result.setdefault("summary", sim.run()))
    t.start()
    try:
        assert gate.inside.wait(30), "the planner was never asked a second time"
        for call in (sim.step, sim.advance, sim.reset, lambda: sim.events, lambda: sim.robot, lambda: sim.summary()):
            with pytest.raises(RuntimeError, match="in use by another thread"):
                call()
    finally:
        gate.release.set()
        t.join(60)
    assert result["summary"]["outcome"] == "reached"
    assert len(sim.events) == result["summary"]["events"]


def test_two_threads_hammering_one_simulation_never_crash():
    sim = dmiasim.Simulation(str(MOVERS), "dmia")
    sim.reset()
    done, refused = [0], [0]
    stop = threading.Event()

    def hammer():
        while not stop.is_set():
            try:
                _, _, terminated, truncated, _ = sim.step()
                done[0] += 1
                if terminated or truncated:
                    stop.set()
            except RuntimeError as e:
                if "the run is over" in str(e):
                    stop.set()
                else:
                    assert "in use by another thread" in str(e)
                    refused[0] += 1

    threads = [threading.Thread(target=hammer) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    assert sim.done and sim.outcome == "reached"
    assert done[0] == sim.step_index  # every accepted call was one whole step


def test_step_from_inside_the_planner_raises_and_the_outputs_stay_whole(tmp_path):
    class Reenters:
        name = "reenters"

        def __init__(self):
            self.sim, self.calls = None, 0

        def solve(self, req):
            self.calls += 1
            if self.calls == 3:
                self.sim.step()
            return dmiasim.plan_exact(req)

    p = Reenters()
    sim = dmiasim.Simulation(str(MOVERS), p)
    p.sim = sim
    out = tmp_path / "run"
    with pytest.raises(RuntimeError, match=r"Simulation.step\(\) was called while this simulation's run\(\) is running "
                                           r"in the same thread \(from inside its planner"):
        sim.run(out=str(out))
    assert sim.outcome == "planner_error"
    events = [json.loads(line) for line in (out / "events.jsonl").read_text().splitlines()]
    assert [e["event"] for e in events] == [0, 1]  # the two whole events; the third never happened
    steps = [int(r.split(",")[0]) for r in (out / "trajectory.csv").read_text().splitlines()[1:]]
    assert steps == list(range(steps[0], steps[-1] + 1))  # one row per step, in order, none twice


def test_reset_and_run_from_inside_the_planner_raise():
    for call in ("reset", "run"):
        class Reenters:
            name = "reenters-" + call

            def solve(self, req):
                getattr(sim, call)()

        sim = dmiasim.Simulation(str(FIG7), Reenters())
        with pytest.raises(RuntimeError, match="from inside its planner"):
            sim.step()
        assert sim.outcome == "planner_error"


def test_reading_the_simulation_from_its_planner_is_allowed():
    seen = []

    class Reads:
        name = "reads"

        def solve(self, req):
            # The loop's own danger check at this moment is what the request carries (the robot
            # may be between two cell centres).
            seen.append((sim.danger.points, req.danger.points, req.danger.path_indices, sim.danger.path_indices))
            return dmiasim.plan_exact(req)

    spec = dmiasim.load_scenario_file(str(MOVERS), {"robot.speed_mps": 3.3})
    sim = dmiasim.Simulation(dmiasim.compile(spec), Reads())
    sim.run()
    danger = [s for s in seen if s[1]]
    assert danger, "the scenario must make danger events"
    for now_points, req_points, req_idx, now_idx in danger:
        assert now_points == req_points and now_idx == req_idx


# ---- Ctrl-C ---------------------------------------------------------------------------------------
def interrupt_child(code, tmp_path):
    """Runs `code` in a child interpreter, sends SIGINT once it printed 'go', returns (output, seconds)."""
    script = tmp_path / "child.py"
    script.write_text(textwrap.dedent(code))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         env=env, cwd=str(tmp_path))
    assert p.stdout.readline().strip() == "go"
    time.sleep(0.5)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    return out, time.monotonic() - t0


PRELUDE = f"""
import sys, time, json
sys.path[:0] = {sys.path!r}
import dmiasim
SLOW = {SLOW_YAML!r}
"""


def test_ctrl_c_stops_run_within_a_step(tmp_path):
    out, seconds = interrupt_child(PRELUDE + """
sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_text(SLOW)))
print("go", flush=True)
try:
    sim.run(out="run")
    print("finished")
except KeyboardInterrupt as e:
    print("KeyboardInterrupt", e.summary["outcome"], sim.outcome, sim.step_index < 10000000)
    print("written", json.load(open("run/summary.json"))["outcome"])
""", tmp_path)
    assert "KeyboardInterrupt interrupted interrupted True" in out, out
    assert "written interrupted" in out, out
    assert seconds < 5, f"{seconds:.1f} s after SIGINT"


def test_ctrl_c_stops_compare_within_a_step(tmp_path):
    (tmp_path / "slow.yaml").write_text(SLOW_YAML)
    out, seconds = interrupt_child(PRELUDE + """
print("go", flush=True)
try:
    dmiasim.compare("slow.yaml", planners=["astar", "dstar-lite"], seeds=[1, 2, 3])
    print("finished")
except KeyboardInterrupt as e:
    print("KeyboardInterrupt", e.summary["outcome"], e.summary["runs_done"], e.summary["runs_total"])
""", tmp_path)
    # The run in progress is cut short and dropped, as the CLI's compare drops it: none of the 6
    # runs finished (each takes many seconds).
    assert "KeyboardInterrupt interrupted 0 6" in out, out
    assert seconds < 5, f"{seconds:.1f} s after SIGINT"


def test_a_python_sigint_handler_still_decides(tmp_path):
    out, _ = interrupt_child(PRELUDE + """
import signal
got = []
signal.signal(signal.SIGINT, lambda sig, frame: got.append(sig))
sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_text(SLOW)))
print("go", flush=True)
summary = sim.run()
print("returned", summary["outcome"], got == [signal.SIGINT])
""", tmp_path)
    assert "returned interrupted True" in out, out


# ---- occupancy, values and results ------------------------------------------------------------------
COST = dmiasim.CostModel()
PATH = [(0, 0), (1, 0), (2, 0)]


@pytest.mark.parametrize("dtype", [bool, np.int8, np.uint8, np.int16, np.uint16, np.int32, np.int64, np.uint64,
                                   np.float16, np.float32, np.float64])
def test_non_zero_is_occupied_for_every_dtype(dtype):
    for value in (1, 2, 255, 256, -256, 0.5, 1e-30, np.inf, -1):
        occ = np.zeros((3, 4), dtype=np.float64)
        occ[0, 1] = value
        with np.errstate(invalid="ignore", over="ignore"), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # inf or -1 into an integer dtype: whatever NumPy makes of it
            occ = occ.astype(dtype)
        if occ[0, 1] == 0:
            continue  # the value does not survive the dtype (e.g. 0.5 as an integer): nothing to test
        assert dmiasim.check_path(COST, occ, PATH) == "occupied cell", (dtype, value)
        assert dmiasim.PlanRequest(occ, (0, 0), (3, 2)).occupied((1, 0))
    assert dmiasim.check_path(COST, np.zeros((3, 4), dtype=dtype), PATH) == "ok"


def test_nan_and_odd_occupancy_is_refused():
    occ = np.zeros((3, 4))
    occ[2, 3] = np.nan
    with pytest.raises(ValueError, match=r"lattice: entry \[2, 3\] is NaN"):
        dmiasim.check_path(COST, occ, PATH)
    with pytest.raises(ValueError, match=r"occupancy: entry \[2, 3\] is NaN"):
        dmiasim.PlanRequest(occ, (0, 0), (1, 1))
    with pytest.raises(TypeError, match="occupancy values must be bool, integer or float"):
        dmiasim.PlanRequest(np.zeros((3, 4), dtype=complex), (0, 0), (1, 1))
    with pytest.raises(ValueError, match=r"must be a 2-D array of shape \(height, width\)"):
        dmiasim.PlanRequest(np.zeros((3, 4, 2)), (0, 0), (1, 1))
    assert dmiasim.check_path(COST, [[0, 1, 0, 0], [0, 0, 0, 0]], PATH) == "occupied cell"  # nested lists


@pytest.mark.parametrize("key", ["w_distance", "w_turn", "w_clearance"])
@pytest.mark.parametrize("value", [-1.0, float("inf"), float("nan"), 1e31])
def test_cost_weights_are_checked_as_the_loader_checks_them(key, value):
    with pytest.raises(ValueError, match=rf"^{key}: .*(outside 0(\.0)? to 1e\+30|NaN)"):
        dmiasim.CostModel(**{key: value})


def test_other_cost_and_request_arguments():
    with pytest.raises(ValueError, match="connectivity: 6 is not allowed; use 4 or 8"):
        dmiasim.CostModel(connectivity=6)
    with pytest.raises(ValueError, match="metric: 'euclid' is not allowed; use unit or octile"):
        dmiasim.CostModel(metric="euclid")
    with pytest.raises(TypeError, match=r"w_turn: expected a number \(got bool\)"):
        dmiasim.CostModel(w_turn=True)
    occ = np.zeros((4, 5))
    with pytest.raises(ValueError, match=r"goal\[0\]: \(5, 0\) lies outside the 5x4 lattice"):
        dmiasim.PlanRequest(occ, (0, 0), (5, 0))
    with pytest.raises(ValueError, match="danger_radius: 0 is outside 1.."):
        dmiasim.PlanRequest(occ, (0, 0), (1, 1), danger_radius=0)
    with pytest.raises(ValueError, match="cell_m: must be > 0"):
        dmiasim.PlanRequest(occ, (0, 0), (1, 1), cell_m=0.0)
    with pytest.raises(TypeError, match="cost: expected a dmiasim.CostModel"):
        dmiasim.PlanRequest(occ, (0, 0), (1, 1), cost="unit")


def test_plan_results_are_checked():
    with pytest.raises(ValueError, match="iterations: -1 is outside 0.."):
        dmiasim.PlanResult([(0, 0)], iterations=-1)
    with pytest.raises(ValueError, match="evaluations: -5 is outside 0.."):
        dmiasim.PlanResult([(0, 0)], evaluations=-5)
    with pytest.raises(ValueError, match="status: 'great' is unknown"):
        dmiasim.PlanResult([(0, 0)], status="great")
    with pytest.raises(ValueError, match="path: status 'exact' needs a path"):
        dmiasim.PlanResult(None, status="exact")
    with pytest.raises(TypeError, match=r"path\[1\]: expected an \(x, y\) pair of integers"):
        dmiasim.PlanResult([(0, 0), (1.5, 0)])


def test_a_planner_answer_outside_the_lattice_is_a_planner_error():
    class Outside:
        name = "outside"

        def solve(self, req):
            return [req.start, (req.start[0], -1)]

    class Floats:
        name = "floats"

        def solve(self, req):
            return np.array([[0.0, 0.0], [1.0, 1.0]])

    with pytest.raises(dmiasim.PlannerError, match=r"planner 'outside' at step 0: solve\(\) path\[1\]: .* lies outside the 32x32"):
        dmiasim.Simulation(str(FIG7), Outside()).run()
    with pytest.raises(dmiasim.PlannerError, match="an array path must hold integers"):
        dmiasim.Simulation(str(FIG7), Floats()).run()


# ---- the registry ----------------------------------------------------------------------------------
class Exact:
    def __init__(self, name):
        self.name = name

    def solve(self, req):
        return dmiasim.plan_exact(req)


def test_a_taken_name_is_refused_everywhere_with_the_rule():
    with pytest.raises(ValueError, match=r"name: planner name 'astar' is taken \(built in\); planner names are unique"):
        dmiasim.register_planner("astar", Exact("x"))
    dmiasim.register_planner("mine", Exact("mine"))
    try:
        with pytest.raises(ValueError, match=r"planner name 'mine' is taken \(registered\).*unregister_planner\('mine'\)"):
            dmiasim.register_planner("mine", Exact("mine"))
        with pytest.raises(ValueError, match=r"planners\[1\]: planner name 'mine' is taken \(registered\)"):
            dmiasim.compare(str(FIG7), planners=["astar", Exact("mine")], seeds=[1])
        with pytest.raises(ValueError, match=r"planner: planner name 'dmia' is taken \(built in\)"):
            dmiasim.Simulation(str(FIG7), Exact("dmia"))
        assert dmiasim.Simulation(str(FIG7), "mine").run()["outcome"] == "reached"  # by its name
    finally:
        assert dmiasim.unregister_planner("mine")
    dmiasim.register_planner("mine", Exact("mine"))  # free again
    assert dmiasim.unregister_planner("mine")


# ---- errors name the argument ------------------------------------------------------------------------
def test_errors_name_the_argument_and_the_rule():
    cases = [
        (lambda: dmiasim.Simulation(42), TypeError, "scenario: expected a Model, a ScenarioSpec or a scenario file name"),
        (lambda: dmiasim.Simulation(str(FIG7), 42), TypeError, "planner: a planner is a name or an object with a solve"),
        (lambda: dmiasim.Simulation(str(FIG7), "nope"), ValueError, "planner: unknown planner 'nope'; known: dmia"),
        (lambda: dmiasim.make_planner("nope"), ValueError, "name: unknown planner 'nope'"),
        (lambda: dmiasim.make_planner("astar", scenario=3), TypeError, "scenario: expected None, a ScenarioSpec"),
        (lambda: dmiasim.evaluate(COST, np.zeros((2, 2)), "ab"), TypeError, "path: expected a sequence of (x, y) cells"),
        (lambda: dmiasim.evaluate("cost", np.zeros((2, 2)), PATH), TypeError, "cost: expected a dmiasim.CostModel"),
        (lambda: dmiasim.plan_exact(None), TypeError, "request: expected a dmiasim.PlanRequest"),
        (lambda: dmiasim.compile("x.yaml"), TypeError, "spec: expected a ScenarioSpec"),
        (lambda: dmiasim.load_scenario_file(str(FIG7), 5), TypeError, "overrides: expected None, a dict"),
        (lambda: dmiasim.load_scenario_file(str(FIG7), ["seed"]), ValueError, "overrides: 'seed' is not KEY.PATH=VALUE"),
        (lambda: dmiasim.compare(str(FIG7), planners="astar"), TypeError, "planners: expected a list"),
        (lambda: dmiasim.compare(str(FIG7), planners=["astar"], seeds=[-1]), ValueError, "seeds[0]: -1 is outside 0.."),
        (lambda: dmiasim.compare(str(FIG7), planners=["astar"], seeds=5), TypeError, "seeds: expected an iterable"),
        (lambda: dmiasim.compare(str(FIG7), planners=["astar"], seeds=[1], equal_tme=True), TypeError,
         "compare() got an unknown option 'equal_tme'"),
        (lambda: dmiasim.compare(str(FIG7), planners=["astar"], seeds=[1], equal_time=1), TypeError,
         "equal_time: expected True or False"),
        (lambda: dmiasim.Simulation(str(FIG7)).reset(seed=-3), ValueError, "seed: -3 is outside 0.."),
        (lambda: dmiasim.Simulation(str(FIG7)).reset(options={"x": 1}), ValueError, "options: no reset options exist"),
        (lambda: dmiasim.Simulation(str(FIG7)).run(frames="all"), ValueError, "frames: 'all' is not allowed"),
    ]
    for call, kind, text in cases:
        with pytest.raises(kind) as e:
            call()
        assert text in str(e.value), (text, str(e.value))
        assert "Unable to cast" not in str(e.value)
