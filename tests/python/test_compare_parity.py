"""compare() against `dmiasim compare`: the same defaults, options and numbers."""
import json
import subprocess

import pytest

import dmiasim
from conftest import FIG7, drop_ms


def test_the_defaults_are_the_clis():
    res = dmiasim.compare(str(FIG7), seeds=[1])
    assert [r.planner for r in res.rows] == dmiasim.planner_names()
    assert "dmia-repair" in dmiasim.planner_names()
    settings = res.to_dict()["settings"]
    assert settings["equal_time"] is False and settings["equal_evaluations"] is False


def test_equal_evaluations_and_every_planner_match_the_binary(binary, tmp_path):
    planners = ["dmia", "ais", "dmia-repair", "astar"]
    cli = tmp_path / "cli"
    subprocess.run([binary, "compare", str(FIG7), "--planners", ",".join(planners), "--seeds", "1-2",
                    "--equal-evaluations", "--out", str(cli), "-q"], check=True, stdout=subprocess.DEVNULL)
    py = tmp_path / "py"
    res = dmiasim.compare(str(FIG7), planners=planners, seeds="1-2", equal_evaluations=True, out=str(py))
    a = json.loads((cli / "compare.json").read_text())
    b = json.loads((py / "compare.json").read_text())
    assert b == res.to_dict()
    assert b["settings"]["equal_evaluations"] is True
    assert drop_ms(a) == drop_ms(b)
    # ais got dmia's evaluations event by event: its events carry the budget.
    ais = [r for r in b["runs"] if r["planner"] == "ais"]
    assert ais and all(None not in r["event_evaluation_budget"] for r in ais)


def test_options_are_checked_as_the_cli_checks_them(tmp_path):
    with pytest.raises(dmiasim.InputError, match="equal"):
        dmiasim.compare(str(FIG7), planners=["dmia", "ais"], seeds=[1], equal_time=True, equal_evaluations=True)
    out = tmp_path / "out"
    dmiasim.compare(str(FIG7), planners=["astar"], seeds=[1], out=str(out))
    with pytest.raises(dmiasim.OutputError, match="exists"):
        dmiasim.compare(str(FIG7), planners=["astar"], seeds=[1], out=str(out))
    dmiasim.compare(str(FIG7), planners=["astar"], seeds=[1], out=str(out), force=True)
    assert (out / "compare-phases.csv").exists()
