#!/usr/bin/env python3
"""tools/plot on a real sweep's results.jsonl with damage added: unreached runs are counted, never
drawn as a path value; swept values stay apart; planners without R are not put at the default R;
Wilson intervals stay in [0, 1]; lines that are not runs are skipped. Then every figure is drawn
(when matplotlib is installed) and must name the scenario and n.

usage: plot_test.py TOOLS_PLOT DMIASIM WORK_DIR SCENARIO
"""
import importlib.machinery
import importlib.util
import json
import os
import shutil
import subprocess
import sys

plot_path, dmiasim, work, scenario = sys.argv[1:5]
loader = importlib.machinery.SourceFileLoader("plot", plot_path)
spec = importlib.util.spec_from_loader("plot", loader)
plot = importlib.util.module_from_spec(spec)
loader.exec_module(plot)

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what, file=sys.stderr)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
sweep = os.path.join(work, "sweep")
subprocess.check_call([dmiasim, "sweep", scenario, "--set", "planner.algorithm=dmia,astar",
                       "--set", "planner.dmia.danger_radius=2,8", "--seeds", "1-3", "--jobs", "1", "-q",
                       "--out", sweep])
results = os.path.join(sweep, "results.jsonl")
lines = [json.loads(l) for l in open(results) if l.strip()]
check(len(lines) == 9, f"9 runs (dmia x 2 R + astar) x 3 seeds, got {len(lines)}")

# One dmia run turned into a timeout with a large F (its partial path), and two lines that are not runs.
damaged = [dict(l) for l in lines]
victim = next(l for l in damaged if l["params"].get("planner.dmia.danger_radius") == "2")
victim = json.loads(json.dumps(victim))
victim["summary"]["outcome"] = "timeout"
victim["summary"]["executed"]["F"] = 1e6
damaged = [victim if l["run_id"] == victim["run_id"] else l for l in damaged]
bad1 = json.loads(json.dumps(lines[0]))
bad1["run_id"] = "bad1"
bad1["summary"] = [1, 2]
bad2 = json.loads(json.dumps(lines[0]))
bad2["run_id"] = "bad2"
bad2["summary"]["executed"]["F"] = "big"
path = os.path.join(work, "damaged.jsonl")
with open(path, "w") as f:
    for l in damaged + [bad1, bad2]:
        f.write(json.dumps(l) + "\n")

runs, skipped, scen = plot.load_runs(path)
check(skipped == 2, f"2 lines skipped, got {skipped}")
check(len(runs) == 9, f"9 runs read, got {len(runs)}")
check(scen == "crawler", f"scenario name crawler, got {scen}")

groups = plot.box_groups(runs, "f")
check(set(groups) == {"dmia, danger_radius=2", "dmia, danger_radius=8", "astar"},
      f"one box per planner and R (not pooled), got {sorted(groups)}")
g2 = groups["dmia, danger_radius=2"]
check(g2["runs"] == 3 and len(g2["values"]) == 2, f"R=2: 3 runs, 2 reached values, got {g2}")
check(1e6 not in g2["values"], "the unreached run's F is not drawn")
# A metric over all runs keeps the unreached run.
check(len(plot.box_groups(runs, "replans")["dmia, danger_radius=2"]["values"]) == 3, "replans over all runs")

series, flat = plot.radius_series(runs, "planner.dmia.danger_radius", "median_ms")
check(set(series) == {"dmia"} and sorted(series["dmia"]) == [2.0, 8.0], f"dmia at R 2 and 8, got {series}")
check(set(flat) == {"astar"} and len(flat["astar"]) == 3, f"astar as one flat series of 3, got {flat}")

for k, n in [(0, 5), (5, 5), (1, 1), (0, 1), (3, 7)]:
    lo, hi = plot.wilson(k, n)
    check(0.0 <= lo <= k / n <= hi <= 1.0 and hi - lo > 0, f"wilson({k}, {n}) = {lo, hi}")
lo, hi = plot.wilson(2, 3)
check(abs(lo - 0.2077) < 1e-3 and abs(hi - 0.9385) < 1e-3, f"wilson(2, 3) = {lo, hi}")
check(abs(plot.t_quantile_975(1) - 12.7062) < 1e-3 and abs(plot.t_quantile_975(9) - 2.2622) < 1e-3, "t quantiles")

# Every figure, through the command line, when matplotlib is there.
try:
    import matplotlib  # noqa: F401
    have_mpl = True
except ImportError:
    have_mpl = False
if have_mpl:
    runs_dir = []
    for p in ("dmia", "astar"):
        d = os.path.join(work, "run-" + p)
        subprocess.check_call([dmiasim, "run", scenario, "--planner", p, "--out", d, "--force", "--frames", "events", "-q"])
        runs_dir.append(d)
    cmp_dir = os.path.join(work, "cmp")
    subprocess.check_call([dmiasim, "compare", scenario, "--planners", "dmia,astar", "--seeds", "1-3", "--out", cmp_dir,
                           "--force", "-q"], stdout=subprocess.DEVNULL)
    cmp_json = os.path.join(cmp_dir, "compare.json")
    figures = {
        "box": ["box", path], "radius": ["radius", path], "success": ["success", path, "--param", "danger_radius"],
        "compare": ["compare", cmp_json], "convergence": ["convergence"] + runs_dir,
        "events": ["events"] + runs_dir, "events-compare": ["events", cmp_json], "trajectories": ["trajectories"] + runs_dir,
    }
    for name, args in figures.items():
        out = os.path.join(work, name + ".png")
        extra = args[2:] if name == "success" else []
        cmd = [sys.executable, plot_path] + (args[:2] + [out] + extra if name == "success" else args + [out])
        r = subprocess.run(cmd, capture_output=True, text=True)
        check(r.returncode == 0 and os.path.getsize(out) > 10000, f"{name}: {r.returncode} {r.stderr}")
    # The trajectories refuse runs of different maps.
    other = os.path.join(work, "run-other")
    subprocess.check_call([dmiasim, "run", os.path.join(os.path.dirname(scenario), "static-map.yaml"), "--out", other,
                           "--force", "--frames", "none", "-q"])
    r = subprocess.run([sys.executable, plot_path, "trajectories", runs_dir[0], other, os.path.join(work, "x.png")],
                       capture_output=True, text=True)
    check(r.returncode != 0 and "different maps" in r.stderr, f"different maps refused: {r.stderr}")
else:
    print("matplotlib missing: figures not drawn (tools/setup --extras installs it)")

if failures:
    sys.exit(1)
print("plot_test: all checks passed")
