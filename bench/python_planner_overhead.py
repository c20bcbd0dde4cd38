#!/usr/bin/env python3
"""The Python binding's own cost per planning event (target: at most 1.5x a C++ A* event on fig7).

A Python planner whose solve() returns the module's A* result runs in the loop beside the C++
`astar`, on the same seeds (identical obstacle motion, so the same events). Per event the
simulation times planner.solve() (PlanResult.wall_ms); for the Python planner that covers the
checking adapter, taking the GIL, building the request object, the Python call, the A* call
through the module and reading the result back. The C++ A* event is the same call without
them. Printed: median and mean event wall time of both, their ratio, and the CPU time of
whole runs per event (process time, so less disturbed by other load on a shared machine).

    PYTHONPATH=build/release/python python3 bench/python_planner_overhead.py scenarios/paper/fig7-crawler.yaml
    ctest --test-dir build/release -L bench -V      # the same, as a CTest test (label bench)

A benchmark, not a test: it asserts nothing about time. On a shared machine wall times are
noisy; instruction counts are not. `--only astar` / `--only py-astar` runs one planner over the
seeds without timing, for callgrind, where the inclusive cost of the planner call per event
compares the two (AStarPlanner::solve for astar, the checking adapter's solve for py-astar):

    valgrind --tool=callgrind --callgrind-out-file=cg.c python3 bench/python_planner_overhead.py \
        scenarios/paper/fig7-crawler.yaml --seeds 1-6 --only astar
    callgrind_annotate --inclusive=yes cg.c | grep -E 'AStarPlanner::solve|CheckedPlanner::solve'
"""
import argparse
import statistics
import sys
import time

import dmiasim


class PyAStar:
    """Returns the module's A* answer: all that differs from `astar` is the binding."""
    name = "py-astar"

    def reset(self, seed):
        self.astar = dmiasim.make_planner("astar")  # a fresh planner per run, as the loop makes astar

    def solve(self, request):
        return self.astar.solve(request)


def run(scenario, planner, seeds, repeats):
    walls, events, cpu = [], 0, 0.0
    for _ in range(repeats):
        for seed in seeds:
            spec = dmiasim.load_scenario_file(scenario, {"seed": seed})
            model = dmiasim.compile(spec)
            sim = dmiasim.Simulation(model, planner)
            t0 = time.process_time()
            sim.run()
            cpu += time.process_time() - t0
            walls += [e.result.wall_ms for e in sim.events]
            events += len(sim.events)
    return walls, events, cpu


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("scenario")
    ap.add_argument("--seeds", default="1-20")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--only", choices=["astar", "py-astar"], help="run one planner, no timing (callgrind)")
    a = ap.parse_args(argv)
    seeds = dmiasim.parse_seeds(a.seeds)
    py = PyAStar()
    if a.only:
        _, n, _ = run(a.scenario, "astar" if a.only == "astar" else py, seeds, 1)
        print(f"{a.only}: {n} planning events")
        return 0
    run(a.scenario, "astar", seeds[:2], 1)  # warm up both paths
    run(a.scenario, py, seeds[:2], 1)
    c_w, c_n, c_cpu = run(a.scenario, "astar", seeds, a.repeats)
    p_w, p_n, p_cpu = run(a.scenario, py, seeds, a.repeats)
    if c_n != p_n:
        print(f"event counts differ: astar {c_n}, py-astar {p_n}", file=sys.stderr)
        return 1
    cm, pm = statistics.median(c_w), statistics.median(p_w)
    ca, pa = statistics.fmean(c_w), statistics.fmean(p_w)
    print(f"scenario {a.scenario}, seeds {a.seeds} x {a.repeats}: {c_n} planning events each")
    print(f"{'':22}{'median ms':>12}{'mean ms':>12}{'run CPU ms/event':>18}")
    print(f"{'astar (C++)':22}{cm:12.4f}{ca:12.4f}{1000 * c_cpu / c_n:18.4f}")
    print(f"{'py-astar (Python)':22}{pm:12.4f}{pa:12.4f}{1000 * p_cpu / p_n:18.4f}")
    print(f"ratio py-astar / astar: median {pm / cm:.3f}, mean {pa / ca:.3f} (target <= 1.5)")
    print(f"binding cost per event: median {1000 * (pm - cm):.1f} us, mean {1000 * (pa - ca):.1f} us")
    return 0


if __name__ == "__main__":
    sys.exit(main())
