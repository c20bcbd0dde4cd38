"""Loading scenarios from Python: files, text, overrides, and the same errors as the CLI."""
import os
import re
import subprocess

import pytest

import dmiasim
from conftest import FIG7, INVALID, ROOM_YAML


def corpus_cases():
    return sorted(p[:-len(".yaml")] for p in os.listdir(INVALID) if p.endswith(".yaml"))


def test_the_corpus_is_there():
    assert len(corpus_cases()) > 50


@pytest.mark.parametrize("case", corpus_cases())
def test_invalid_corpus_gives_the_cli_message(case, monkeypatch):
    # The message the CLI prints first for tests/invalid/<case>.yaml (run from that folder).
    expected = (INVALID / f"{case}.expected").read_text().splitlines()[0]
    monkeypatch.chdir(INVALID)
    if expected == "OK":
        dmiasim.compile(dmiasim.load_scenario_file(f"{case}.yaml"))
        return
    with pytest.raises(dmiasim.InputError) as info:
        dmiasim.compile(dmiasim.load_scenario_file(f"{case}.yaml"))
    e = info.value
    assert str(e) == expected
    assert isinstance(e, ValueError)
    # file:line:col: key: message; fix -> the attributes carry the parts.
    m = re.match(r"^([^:]+):(\d+):(\d+): ", expected)
    if m:
        assert (e.file, e.line, e.column) == (m.group(1), int(m.group(2)), int(m.group(3)))
    if e.key:
        assert f"{e.key}: " in expected
    assert e.message and e.message in expected


def test_error_attributes_of_an_unknown_key():
    with pytest.raises(dmiasim.InputError) as info:
        dmiasim.load_scenario_text(ROOM_YAML + "plannr: {}\n", file_name="room.yaml")
    e = info.value
    assert e.file == "room.yaml"
    assert e.line == 9 and e.column == 1
    assert e.key == "plannr"
    assert "unknown key" in e.message


def test_overrides_as_dict_list_and_pairs():
    a = dmiasim.load_scenario_file(str(FIG7), {"seed": 5, "planner.dmia.danger_radius": 8})
    b = dmiasim.load_scenario_file(str(FIG7), ["seed=5", "planner.dmia.danger_radius=8"])
    c = dmiasim.load_scenario_file(str(FIG7), [("seed", 5), ("robot.goal", [30, 31])])
    assert a.seed == b.seed == c.seed == 5
    assert a.danger_radius == b.danger_radius == 8
    assert c.goal == (30, 31)
    assert a.to_dict() == b.to_dict()


def test_a_bad_override_is_checked_like_the_files_own_key():
    with pytest.raises(dmiasim.InputError) as info:
        dmiasim.load_scenario_file(str(FIG7), {"planner.dmia.danger_radius": 0})
    assert info.value.key == "planner.dmia.danger_radius"
    with pytest.raises(ValueError):
        dmiasim.load_scenario_file(str(FIG7), ["no-equals-sign"])


def test_text_and_file_give_the_same_spec(tmp_path):
    f = tmp_path / "room.yaml"
    f.write_text(ROOM_YAML)
    assert dmiasim.load_scenario_file(str(f)).to_dict() == \
        dmiasim.load_scenario_text(ROOM_YAML, file_name=str(f), base_dir=str(tmp_path)).to_dict()


def test_same_message_as_the_binary(binary, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(ROOM_YAML.replace("max_steps: 100", "max_steps: -4"))
    r = subprocess.run([binary, "run", str(bad), "--out", str(tmp_path / "o"), "-q"], capture_output=True, text=True)
    assert r.returncode == 2
    with pytest.raises(dmiasim.InputError) as info:
        dmiasim.load_scenario_file(str(bad))
    assert r.stderr.splitlines()[0] == str(info.value)
