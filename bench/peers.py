#!/usr/bin/env python3
"""dmiasim beside the planners and loops people would use instead, in one run, as ratios.

The peers live in ../shared/peers next to the repository (or --peers): nav2's NavFn planner
(navfn/, driven by its own harness) and a plain Box2D 2.4.1 loop with the same 60 bouncing bodies
as physics60.yaml (box2d-loop/). This script builds them from there into BUILD/peers (never
copying their code into the project), runs each beside our counterpart and prints

  - warehouse first plan (nav2's warehouse map, (20, 20) to (985, 1653)): NavFn's Dijkstra
    against our A* with distance only (octile, w_turn = w_clearance = 0), A* with the full cost F
    and D* Lite's full-cost first plan (search_maps_bench);
  - the loop: CPU per step of `dmiasim run physics60.yaml` (frames off) against raw_box2d,
    each as (a long run - a short run) / the steps between, so start-up and loading cancel out.

With --callgrind it also counts instructions (valgrind's callgrind; they do not depend on the
load of a shared machine): per plan inside the planners' solve() and NavFn's search, per step of
the whole programs. Times are printed with the load average they were measured under.
A missing peer folder, map or tool skips its rows, saying why; the exit status is then still 0.

usage: bench/peers.py [--build build/release] [--peers DIR] [--maps DIR] [--callgrind] [--only plans|loop]
"""
import argparse
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("--build", default=os.path.join(ROOT, "build", "release"))
p.add_argument("--peers", default=os.environ.get("DMIASIM_PEERS_DIR", os.path.join(ROOT, "..", "shared", "peers")))
p.add_argument("--maps", default=os.environ.get("DMIASIM_ROS_MAPS_DIR",
                                                os.path.join(ROOT, "..", "shared", "data", "ros-maps")))
p.add_argument("--callgrind", action="store_true", help="also count instructions (slow: about 2 minutes)")
p.add_argument("--short-steps", type=int, default=1000)
p.add_argument("--long-steps", type=int, default=6000)
p.add_argument("--only", choices=("all", "plans", "loop"), default="all",
               help="plans: only the warehouse first plans; loop: only the Box2D loop")
a = p.parse_args()


def skip(what, why):
    print(f"skipped: {what}: {why}")


def load():
    return "load average %.1f %.1f %.1f" % os.getloadavg()


def build_peer(name, sources, flags, libs, out_dir):
    """g++ as the peer's README says; rebuilt only when a source is newer than the binary."""
    exe = os.path.join(out_dir, name)
    if os.path.exists(exe) and all(os.path.getmtime(s) <= os.path.getmtime(exe) for s in sources):
        return exe
    cmd = ["g++", "-O3", "-DNDEBUG", "-std=c++17", *flags, *sources, "-o", exe, *libs]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        skip(name, "build failed: " + " ".join(cmd) + "\n" + r.stderr[-2000:])
        return None
    return exe


def child_cpu_s(cmd, **kw):
    """Runs cmd to completion; returns (CPU seconds of the child, its stdout)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise RuntimeError(" ".join(cmd) + " failed:\n" + r.stderr[-2000:])
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), r.stdout


def callgrind(cmd, toggle=None):
    """Instructions counted by callgrind (inside functions matching `toggle` when given)."""
    with tempfile.TemporaryDirectory(prefix="dmiasim-peers-cg-") as d:
        out = os.path.join(d, "cg.out")
        vg = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}"]
        if toggle:
            vg.append(f"--toggle-collect={toggle}")
        r = subprocess.run(vg + cmd, capture_output=True, text=True)
        m = re.search(r"Collected : (\d+)", r.stderr)
        if r.returncode != 0 or not m:
            raise RuntimeError(" ".join(cmd) + " under callgrind failed:\n" + r.stderr[-2000:])
        return int(m.group(1))


def ratio_line(what, ours, peer, unit):
    r = ours / peer if peer else float("nan")
    return f"| {what} | {ours:,.4g} {unit} | {peer:,.4g} {unit} | {r:.2f}x |"


if not os.path.isdir(a.peers):
    skip("every peer", f"no peers folder at {a.peers} (give --peers or DMIASIM_PEERS_DIR)")
    sys.exit(0)
peer_bin = os.path.join(a.build, "peers")
os.makedirs(peer_bin, exist_ok=True)
have_cg = a.callgrind and shutil.which("valgrind") is not None
if a.callgrind and not have_cg:
    skip("instruction counts", "valgrind not found")
print(load())

# ---- warehouse first plan against NavFn -------------------------------------------------------
navfn_dir = os.path.join(a.peers, "navfn")
pgm = os.path.join(a.maps, "warehouse.pgm")
search_bench = os.path.join(a.build, "bench", "search_maps_bench")
if a.only == "loop":
    pass  # asked for the loop only
elif not os.path.isdir(navfn_dir):
    skip("NavFn", f"{navfn_dir} not found")
elif not os.path.exists(pgm):
    skip("NavFn", f"{pgm} not found (give --maps or DMIASIM_ROS_MAPS_DIR)")
elif not os.path.exists(search_bench):
    skip("NavFn", f"{search_bench} not built (cmake --build --preset release)")
else:
    navfn = build_peer("navfn_harness", [os.path.join(navfn_dir, "navfn.cpp"), os.path.join(navfn_dir, "navfn_harness.cc")],
                       ["-I" + os.path.join(navfn_dir, "shim")], [], peer_bin)
    if navfn:
        query = [pgm, "0.65", "0.1", "20", "20", "985", "1653", "dijkstra"]
        out = subprocess.run([navfn, *query, "5"], capture_output=True, text=True, check=True).stdout
        navfn_ms = float(re.search(r"wall_median_ms=([0-9.]+)", out).group(1))
        env = dict(os.environ, DMIASIM_ROS_MAPS_DIR=a.maps)
        out = subprocess.run([search_bench, "--benchmark_filter=Warehouse_FirstPlan", "--benchmark_format=json"],
                             capture_output=True, text=True, check=True, env=env).stdout
        bench = {b["name"].split("/")[0]: b for b in json.loads(out)["benchmarks"]}
        names = {"BM_Warehouse_FirstPlan_AStar_DistanceOnly": "A*, distance only",
                 "BM_Warehouse_FirstPlan_AStar": "A*, full cost F",
                 "BM_Warehouse_FirstPlan_DStarLite": "D* Lite, full cost F"}
        print(f"\nwarehouse first plan, wall time per plan ({load()}); NavFn: median of 5, ours: mean of the benchmark's iterations")
        print("| planner | ours | NavFn Dijkstra | ratio | |\n|---|---|---|---|---|")
        for key, label in names.items():
            if key in bench and "error_message" not in bench[key]:
                print(ratio_line(label, bench[key]["real_time"], navfn_ms, "ms") +
                      f" ours {bench[key]['cpu_time']:.4g} ms CPU |")
        if "BM_Warehouse_FirstPlan_AStar" in bench and "BM_Warehouse_FirstPlan_DStarLite" in bench:
            d, s = bench["BM_Warehouse_FirstPlan_DStarLite"], bench["BM_Warehouse_FirstPlan_AStar"]
            print(f"D* Lite's full-cost first plan / A*'s: {d['cpu_time'] / s['cpu_time']:.2f}x CPU")
        if have_cg:
            # NavFn: one plan = a run with two plans minus a run with one (the map load cancels).
            nav_ir = callgrind([navfn, *query, "2"]) - callgrind([navfn, *query, "1"])
            print("\nwarehouse first plan, instructions per plan (callgrind)")
            print("| planner | ours | NavFn Dijkstra | ratio |\n|---|---|---|---|")
            for key, label, toggle, iters in (
                    ("BM_Warehouse_FirstPlan_AStar_DistanceOnly", "A*, distance only", "dmiasim::AStarPlanner::solve*", 5),
                    ("BM_Warehouse_FirstPlan_AStar", "A*, full cost F", "dmiasim::AStarPlanner::solve*", 3),
                    ("BM_Warehouse_FirstPlan_DStarLite", "D* Lite, full cost F", "dmiasim::DStarLitePlanner::solve*", 3)):
                ir = callgrind([search_bench, f"--benchmark_filter={key}/"], toggle) / iters
                print(ratio_line(label, ir, nav_ir, "Ir"))

# ---- the loop against a plain Box2D loop ------------------------------------------------------
loop_dir = os.path.join(a.peers, "box2d-loop")
dmiasim = os.path.join(a.build, "src", "app", "dmiasim")
if a.only == "plans":
    pass  # asked for the plans only
elif not os.path.isdir(loop_dir):
    skip("Box2D loop", f"{loop_dir} not found")
elif not os.path.exists(dmiasim):
    skip("Box2D loop", f"{dmiasim} not built")
else:
    raw = build_peer("raw_box2d", [os.path.join(loop_dir, "raw_box2d.cc")], [], ["-lbox2d"], peer_bin)
    # The same peer source linked with our shim that turns Box2D's profile timers off, as dmiasim
    # turns them off (src/physics/world.cc): the like-for-like row.
    raw_nt = build_peer("raw_box2d_no_timers", [os.path.join(loop_dir, "raw_box2d.cc"),
                                                os.path.join(HERE, "shims", "box2d_no_timers.cc")], [], ["-lbox2d"], peer_bin)
    if raw:
        bodies = os.path.join(loop_dir, "physics60.bodies")
        scenario = os.path.join(loop_dir, "physics60.yaml")
        with tempfile.TemporaryDirectory(prefix="dmiasim-peers-") as work:
            def ours(steps):
                return [dmiasim, "run", scenario, "--out", os.path.join(work, f"run{steps}"), "--force", "-q",
                        "--frames", "none", "--set", f"max_steps={steps}"]

            def theirs(steps):
                return [raw, bodies, str(steps)]

            def theirs_nt(steps):
                return [raw_nt, bodies, str(steps)]

            n0, n1 = a.short_steps, a.long_steps
            per = {}
            runs = [("ours", ours), ("raw", theirs)] + ([("raw_nt", theirs_nt)] if raw_nt else [])
            for who, cmd in runs:
                per[who] = (child_cpu_s(cmd(n1))[0] - child_cpu_s(cmd(n0))[0]) / (n1 - n0) * 1e6
            print(f"\n60 bouncing bodies, frames off: CPU per step ({load()}), ({n1}-step run - {n0}-step run) / {n1 - n0}")
            print("dmiasim turns Box2D's profile timers off (src/physics/world.cc); the first row is against Box2D as")
            print("it ships (timers on), the second like for like (the peer linked with bench/shims/box2d_no_timers.cc)")
            print("| loop | ours | plain Box2D | ratio |\n|---|---|---|---|")
            print(ratio_line("dmiasim run physics60.yaml, against Box2D as shipped", per["ours"], per["raw"], "us"))
            if "raw_nt" in per:
                print(ratio_line("dmiasim run physics60.yaml, like for like", per["ours"], per["raw_nt"], "us"))
            if have_cg:
                c0, c1 = 1000, 3000  # fewer steps: callgrind runs them about 50 times slower
                ours_ir = (callgrind(ours(c1)) - callgrind(ours(c0))) / (c1 - c0)
                raw_ir = (callgrind(theirs(c1)) - callgrind(theirs(c0))) / (c1 - c0)
                print(f"\ninstructions per step (callgrind, ({c1} - {c0}) steps)")
                print("| loop | ours | plain Box2D | ratio |\n|---|---|---|---|")
                print(ratio_line("dmiasim run physics60.yaml, against Box2D as shipped", ours_ir, raw_ir, "Ir"))
                if raw_nt:
                    nt_ir = (callgrind(theirs_nt(c1)) - callgrind(theirs_nt(c0))) / (c1 - c0)
                    print(ratio_line("dmiasim run physics60.yaml, like for like", ours_ir, nt_ir, "Ir"))
