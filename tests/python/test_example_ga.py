"""The worked example examples/python/ga_planner.py, run as a user runs it: its table and frame."""
import os
import re
import subprocess
import sys

import dmiasim
from conftest import FIG7, SOURCE_DIR


def test_ga_example_prints_its_table_beside_dmia_ais_astar_and_writes_a_frame(tmp_path):
    frame = tmp_path / "ga.png"
    out = tmp_path / "compare"
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python" / "ga_planner.py"), str(FIG7),
                        "--seeds", "1-2", "--frame", str(frame), "--out", str(out)],
                       capture_output=True, text=True, env=dict(os.environ), timeout=300)
    print(r.stdout)
    assert r.returncode == 0, r.stderr
    # The main table's rows: the planner, then its reached runs as k/n.
    rows = {m.group(1): m.group(0) for m in re.finditer(r"^(dmia|ais|astar|ga) +[0-9]+/[0-9]+ .*$", r.stdout, re.M)}
    assert set(rows) == {"dmia", "ais", "astar", "ga"}
    # A* is exact: F/F* = 1; the GA's own figures are whatever they are (F/F* >= 1). The row ends
    # F/F* mean, F/F* median, fallbacks, infeasible.
    astar_cols = rows["astar"].split()
    assert astar_cols[-4:-2] == ["1.0000", "1.0000"]
    ga_ratio = float(rows["ga"].split()[-4])
    assert ga_ratio >= 1.0
    assert (out / "compare.json").exists()
    if dmiasim.HAVE_RENDER:
        assert frame.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert "frame: " in r.stdout
