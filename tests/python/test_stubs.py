"""The type stubs: every public name of the extension is in _dmiasim.pyi, with its members, and the
stub names nothing the extension lacks; the package ships py.typed."""
import ast
import os

import dmiasim
from dmiasim import _dmiasim

STUB_DIR = os.path.dirname(dmiasim.__file__)
ALIASES = {"CellLike", "PathLike", "Overrides", "FileName", "PlannerObject", "PlannerArg", "Observation", "Info",
           "Action"}  # typing helpers that exist in the stub only


def stub_names(path):
    tree = ast.parse(open(path).read())
    names, members = set(), {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef) and node.name in ALIASES:
            continue
        if isinstance(node, ast.ClassDef):
            names.add(node.name)
            members[node.name] = {n.name for n in node.body if isinstance(n, ast.FunctionDef)} | {
                n.target.id for n in node.body if isinstance(n, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets)
    return names - ALIASES, members


def test_the_stub_lists_the_extension():
    names, members = stub_names(os.path.join(STUB_DIR, "_dmiasim.pyi"))
    public = {n for n in dir(_dmiasim) if not (n.startswith("__") and n.endswith("__"))} | {"__version__"}
    assert names == public
    for cls, stubbed in members.items():
        obj = getattr(_dmiasim, cls)
        if issubclass(obj, BaseException):
            continue  # the error types' attributes are set per instance
        runtime = {n for n in dir(obj) if not n.startswith("_")} | ({"__init__"} if "__init__" in stubbed else set())
        assert stubbed == runtime, cls


def test_the_package_stub_and_marker():
    assert os.path.exists(os.path.join(STUB_DIR, "py.typed"))
    names, _ = stub_names(os.path.join(STUB_DIR, "__init__.pyi"))
    for n in ("scenarios_dir", "scenario_path", "render_frame", "write_png"):
        assert n in names and hasattr(dmiasim, n) or (n in ("render_frame", "write_png") and not dmiasim.HAVE_RENDER)


def test_the_shipped_scenarios():
    d = dmiasim.scenarios_dir()
    assert os.path.isfile(os.path.join(d, "paper", "fig7-crawler.yaml"))
    assert os.path.isfile(os.path.join(d, "maps", "office.yaml"))
    p = dmiasim.scenario_path("examples/ros-map.yaml")  # it reads ../maps: the layout is kept
    assert dmiasim.Simulation(p, "astar").run()["outcome"] == "reached"
    import pytest
    with pytest.raises(FileNotFoundError, match="no shipped scenario 'paper/nope.yaml'"):
        dmiasim.scenario_path("paper/nope.yaml")
