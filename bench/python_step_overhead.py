#!/usr/bin/env python3
"""The cost of the Gymnasium-style step() loop per step, against run() (target: at most 1.2x).

The same scenario and seeds run three ways: `run()` (the whole loop in C++, GIL released once),
a Python loop over `step()` (each call returns the observation dict with its NumPy views, the
reward, terminated, truncated and the info dict), and a Python loop over `advance()` (a bool, no
observation). Every way runs the same steps (the runs are deterministic and identical: checked);
per step the process time of each is printed, and the ratios to run(). Rounds alternate the three
ways so load on a shared machine falls on all of them alike; the median round is reported.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_step_overhead.py scenarios/paper/fig7-crawler.yaml
    ctest --test-dir build/release -L bench -R python_step -V     # the same as a CTest test

A benchmark, not a test: it asserts nothing about time.
"""
import argparse
import statistics
import sys
import time

import dmiasim


def by_run(model, planner):
    sim = dmiasim.Simulation(model, planner)
    t0 = time.process_time()
    sim.run()
    return time.process_time() - t0, sim.step_index, sim.executed.total


def by_step(model, planner):
    sim = dmiasim.Simulation(model, planner)
    t0 = time.process_time()
    sim.reset()
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = sim.step()
    return time.process_time() - t0, sim.step_index, sim.executed.total


def by_advance(model, planner):
    sim = dmiasim.Simulation(model, planner)
    t0 = time.process_time()
    while sim.advance():
        pass
    return time.process_time() - t0, sim.step_index, sim.executed.total


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--seeds", default="1-5")
    ap.add_argument("--rounds", type=int, default=7)
    ap.add_argument("--planner", default=None, help="default: the scenario's")
    a = ap.parse_args(argv)
    seeds = dmiasim.parse_seeds(a.seeds)
    models = [dmiasim.compile(dmiasim.load_scenario_file(a.scenario, {"seed": s})) for s in seeds]
    ways = {"run": by_run, "step": by_step, "advance": by_advance}
    per_step = {k: [] for k in ways}
    for _ in range(a.rounds):
        for name, way in ways.items():
            total_s, steps, outcomes = 0.0, 0, []
            for m in models:
                t, n, f = way(m, a.planner)
                total_s += t
                steps += n
                outcomes.append((n, f))
            per_step[name].append(total_s / steps * 1e6)
            if name == "run":
                reference = outcomes
            elif outcomes != reference:
                sys.exit(f"{name}: the runs differ from run(): {outcomes} against {reference}")
    med = {k: statistics.median(v) for k, v in per_step.items()}
    print(f"scenario {a.scenario}, seeds {a.seeds}, {a.rounds} rounds, {steps} steps per round")
    for k in ways:
        print(f"  {k:8s} {med[k]:8.2f} us/step (median round; min {min(per_step[k]):.2f}, max {max(per_step[k]):.2f})")
    print(f"  step/run    {med['step'] / med['run']:.3f}x")
    print(f"  advance/run {med['advance'] / med['run']:.3f}x")


if __name__ == "__main__":
    main()
