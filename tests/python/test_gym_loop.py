"""The Gymnasium-style loop: reset(seed) -> (observation, info), step() -> (observation, reward,
terminated, truncated, info), the action mode, and events after every kind of run."""
import numpy as np
import pytest

import dmiasim
from conftest import FIG7, MOVERS, ROOM_YAML

OBS_KEYS = {"lattice", "known_lattice", "robot_m", "robot_cell", "memory", "danger"}


def loop(sim):
    """Steps to the end; returns the summed reward, the info dicts and the flags of the last step."""
    rewards, infos = [], []
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = sim.step()
        rewards.append(reward)
        infos.append(info)
    return sum(rewards), infos, terminated, truncated, obs


def test_reset_gives_the_observation_and_the_initial_event():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    obs, info = sim.reset(seed=2)
    assert set(obs) == OBS_KEYS
    lat = obs["lattice"]
    assert lat.shape == (32, 32) and lat.dtype == np.uint8 and not lat.flags.writeable
    assert np.array_equal(lat, sim.lattice) and np.shares_memory(lat, sim.lattice)
    assert obs["robot_m"].dtype == np.float64 and tuple(obs["robot_m"]) == sim.robot["position_m"]
    assert tuple(obs["robot_cell"]) == sim.robot["cell"] == sim.model.spec.start
    mem = obs["memory"]
    assert mem.dtype == np.int32 and mem.shape[1] == 2
    assert [tuple(c) for c in mem] == sim.memory and tuple(mem[-1]) == (31, 31)
    assert obs["danger"].shape == (0, 2)
    assert info["step"] == 0 and info["outcome"] == "running"
    assert [e.trigger for e in info["events"]] == ["initial"]
    assert sim.model.spec.seed == 2


def test_the_loop_sums_its_rewards_to_minus_the_executed_F_and_ends_terminated():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    sim.reset(seed=1)
    total, infos, terminated, truncated, obs = loop(sim)
    assert terminated and not truncated and sim.outcome == "reached"
    assert total == pytest.approx(-sim.executed.total) and total < 0
    assert infos[-1]["outcome"] == "reached" and infos[-1]["step"] == sim.step_index
    # Every event of the run shows up in exactly one info dict, in order.
    handed_out = [e.index for info in infos for e in info["events"]]
    assert handed_out == [e.index for e in sim.events][1:]  # the initial one came with reset()
    assert tuple(obs["robot_cell"]) == (31, 31)
    with pytest.raises(RuntimeError, match=r"the run is over \(outcome reached\); call reset\(\)"):
        sim.step()


def test_reset_seed_runs_what_the_seed_override_runs():
    for seed in (1, 4):
        ref = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(str(MOVERS), {"seed": seed})), "astar")
        ref.run()
        sim = dmiasim.Simulation(str(MOVERS), "astar")
        sim.reset(seed=seed)
        loop(sim)
        assert (sim.step_index, sim.executed.total, sim.replans) == (ref.step_index, ref.executed.total, ref.replans)
        again_obs, _ = sim.reset()  # None keeps the seed: the same run again
        loop(sim)
        assert (sim.step_index, sim.executed.total) == (ref.step_index, ref.executed.total)


def test_the_step_limit_truncates():
    spec = dmiasim.load_scenario_file(str(FIG7), {"max_steps": 20})
    sim = dmiasim.Simulation(dmiasim.compile(spec), "astar")
    sim.reset()
    _, infos, terminated, truncated, _ = loop(sim)
    assert truncated and not terminated and sim.outcome == "timeout" and len(infos) == 20


def test_an_unreachable_goal_is_over_at_reset():
    yaml = ROOM_YAML + "obstacles:\n  - {id: wall, type: static, shape: {box: [0.8, 7.9]}, pose: {position_m: [5.5, 4.0]}}\n"
    sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_text(yaml)))
    obs, info = sim.reset()
    assert info["outcome"] == "no_path" and sim.done and info["events"] == []
    with pytest.raises(RuntimeError, match="the run is over"):
        sim.step()


def test_danger_in_the_observation_is_the_loops_danger():
    sim = dmiasim.Simulation(str(MOVERS), "astar")
    sim.reset()
    seen = 0
    terminated = truncated = False
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = sim.step()
        assert [tuple(c) for c in obs["danger"]] == sim.danger.points
        seen += sum(e.trigger == "danger" for e in info["events"])
    assert seen >= 1


def test_events_are_kept_after_run_with_outputs(tmp_path):
    a = dmiasim.Simulation(str(MOVERS))
    a.run()
    b = dmiasim.Simulation(str(MOVERS))
    b.run(out=str(tmp_path / "run"))
    assert len(a.events) == len(b.events) >= 3
    assert [(e.step, e.trigger, e.result.path) for e in a.events] == [(e.step, e.trigger, e.result.path) for e in b.events]
    lines = (tmp_path / "run" / "events.jsonl").read_text().splitlines()
    assert len(lines) == len(b.events)


def test_advance_is_the_bool_loop():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    n = 0
    while sim.advance():
        n += 1
    assert sim.outcome == "reached" and n + 1 == sim.step_index
    assert not sim.advance()


def test_an_action_outside_action_mode_is_refused():
    sim = dmiasim.Simulation(str(FIG7), "astar")
    with pytest.raises(ValueError, match="action: only with Simulation"):
        sim.step(0)


# ---- the action mode ----------------------------------------------------------------------------
def room(extra=""):
    return dmiasim.compile(dmiasim.load_scenario_text(ROOM_YAML + extra))


def test_actions_drive_the_robot_to_the_goal():
    sim = dmiasim.Simulation(room(), actions=True)
    assert sim.action_mode and sim.planner_name == "action"
    obs, info = sim.reset()
    assert tuple(obs["robot_cell"]) == (0, 0) and [tuple(c) for c in obs["memory"]] == [(0, 0)]
    driven = [(0, 0)]
    total = 0.0
    terminated = False
    while not terminated:
        x, y = (int(v) for v in obs["robot_cell"])
        action = 1 if (x < 9 and y < 7) else (0 if x < 9 else 2)  # NE, then E or N
        obs, reward, terminated, truncated, info = sim.step(action)
        assert not truncated and "refused" not in info
        assert info["sim_steps"] >= 1
        driven.append(tuple(int(v) for v in obs["robot_cell"]))
        total += reward
    assert sim.outcome == "reached" and driven[-1] == (9, 7)
    # The reward is minus F of the cells driven, scored by the cost model.
    f = dmiasim.evaluate(dmiasim.CostModel(), np.zeros((8, 10), dtype=np.uint8), driven)
    assert total == pytest.approx(-f.total) and sim.executed.total == pytest.approx(f.total)


def test_an_action_into_an_obstacle_is_refused_and_the_robot_stays():
    extra = "obstacles:\n  - {id: box, type: static, shape: {box: [0.8, 0.8]}, pose: {position_m: [1.5, 0.5]}}\n"
    sim = dmiasim.Simulation(room(extra), actions=True)
    obs, _ = sim.reset()
    obs, reward, terminated, truncated, info = sim.step((1, 0))
    assert info["refused"] == "occupied" and tuple(obs["robot_cell"]) == (0, 0) and reward == 0.0
    obs, reward, *_ = sim.step(None)  # stay one step
    assert tuple(obs["robot_cell"]) == (0, 0)
    obs, *_ = sim.step(2)  # N
    assert tuple(obs["robot_cell"]) == (0, 1)


def test_bad_actions_name_the_rule():
    sim = dmiasim.Simulation(room(), actions=True)
    sim.reset()
    with pytest.raises(ValueError, match=r"action: \(2, 2\) is not a neighbour"):
        sim.step((2, 2))
    with pytest.raises(ValueError, match=r"action: 8 is outside 0..7"):
        sim.step(8)
    with pytest.raises(ValueError, match="outside the 10x8 lattice"):
        sim.step(4)  # W of (0, 0)
    with pytest.raises(TypeError, match="action: expected an"):
        sim.step("north")
    with pytest.raises(RuntimeError, match="run\\(\\) needs a planner"):
        dmiasim.Simulation(room(), actions=True).run()
    with pytest.raises(ValueError, match="planner: must be None with actions=True"):
        dmiasim.Simulation(room(), planner="astar", actions=True)
