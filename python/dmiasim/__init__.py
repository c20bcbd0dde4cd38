"""dmiasim: DMIA-PP path planning in a simulated dynamic world, from Python.

The names are the C++ library's (README.md, "Python module"); the loop follows Gymnasium's
reset()/step() convention without depending on Gymnasium:

    import dmiasim
    sim = dmiasim.Simulation(dmiasim.scenario_path("paper/fig7-crawler.yaml"), planner="dmia")
    obs, info = sim.reset(seed=3)
    terminated = truncated = False
    while not (terminated or truncated):
        obs, reward, terminated, truncated, info = sim.step()
    print(sim.outcome, sim.executed.total)

    result = dmiasim.compare(dmiasim.scenario_path("paper/fig7-crawler.yaml"),
                             planners=["dmia", "astar", my_planner], seeds=range(1, 21))
    print(result.table())

A planner is any object with ``solve(request) -> PlanResult | [(x, y), ...] | None`` and
optionally ``reset(seed)`` (called before every run) and ``name``.
"""
import atexit as _atexit
import os as _os

from ._dmiasim import *  # noqa: F401,F403  (the extension; see help(dmiasim._dmiasim))
from ._dmiasim import __version__, HAVE_RENDER, _unregister_python_planners

_HERE = _os.path.dirname(_os.path.abspath(__file__))


def scenarios_dir():
    """The folder of the scenarios this package ships: paper/, examples/ and maps/."""
    return _os.path.join(_HERE, "scenarios")


def scenario_path(name):
    """The path of a shipped scenario, e.g. scenario_path("paper/fig7-crawler.yaml").

    Raises FileNotFoundError naming the shipped folder when there is no such file."""
    path = _os.path.join(scenarios_dir(), name)
    if not _os.path.isfile(path):
        raise FileNotFoundError(f"scenario_path: no shipped scenario '{name}' under {scenarios_dir()} "
                                "(the names are paper/*.yaml and examples/*.yaml)")
    return path


if HAVE_RENDER:
    from ._dmiasim import _renderer_for

    def render_frame(simulation, width_px=None, event=None):
        """The current frame as a (height, width, 3) uint8 array, top row first.

        The one to call in a loop: the renderer (its GL context) is made at the first call and kept
        with the simulation for its model and width, so a call costs one draw and a readback."""
        return _renderer_for(simulation, width_px).render(simulation, event)

    def write_png(simulation, path, width_px=None, event=None):
        """Writes the current frame as PNG, with the renderer render_frame() keeps."""
        _renderer_for(simulation, width_px).write_png(simulation, _os.fspath(path), event)

# Registered Python planners hold Python objects: let them go while the interpreter still runs.
_atexit.register(_unregister_python_planners)
