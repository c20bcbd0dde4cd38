#!/usr/bin/env python3
"""Peak memory and time of `dmiasim report` on a large results.jsonl.

Runs a real sweep (3 planners x 4 seeds of scenarios/examples/bouncing.yaml), replicates its lines
to --lines lines with distinct run ids and seeds (about 3.6 KB a line: 50,000 lines are 180 MB),
then runs `dmiasim report` under /usr/bin/time -v and prints its peak RSS and user time. The file
is made in a scratch folder and removed afterwards; nothing large is kept.

usage: report_memory.py DMIASIM SCENARIO [--lines N] [--work DIR]
By hand: bench/report_memory.py build/release/src/app/dmiasim scenarios/examples/bouncing.yaml --lines 50000
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
p.add_argument("dmiasim")
p.add_argument("scenario")
p.add_argument("--lines", type=int, default=2000)
p.add_argument("--work")
a = p.parse_args()

work = a.work or tempfile.mkdtemp(prefix="dmiasim-report-memory-")
try:
    seed_dir = os.path.join(work, "seed")
    shutil.rmtree(seed_dir, ignore_errors=True)
    subprocess.check_call([a.dmiasim, "sweep", a.scenario, "--set", "planner.algorithm=dmia,ais,astar", "--seeds", "1-4",
                           "--jobs", "1", "-q", "--out", seed_dir])
    lines = [json.loads(l) for l in open(os.path.join(seed_dir, "results.jsonl")) if l.strip()]
    big = os.path.join(work, "big")
    os.makedirs(big, exist_ok=True)
    path = os.path.join(big, "results.jsonl")
    with open(path, "w") as f:
        for i in range(a.lines):
            r = lines[i % len(lines)]
            r["run_id"] = "%016x" % (i * 2654435761 % (1 << 64))
            r["seed"] = 1000 + i
            f.write(json.dumps(r, separators=(",", ":"), sort_keys=True) + "\n")
    size_mb = os.path.getsize(path) / 1e6
    r = subprocess.run(["/usr/bin/time", "-v", a.dmiasim, "report", big], stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"report failed ({r.returncode}): {r.stderr[-2000:]}")
    rss_kb = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1))
    user_s = float(re.search(r"User time \(seconds\): ([\d.]+)", r.stderr).group(1))
    wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", r.stderr).group(1)
    print(f"report_memory: {a.lines} lines, {size_mb:.1f} MB: peak RSS {rss_kb / 1024:.1f} MiB, "
          f"user {user_s:.2f} s, wall {wall}")
finally:
    if not a.work:
        shutil.rmtree(work, ignore_errors=True)
