"""dmiasim: DMIA-PP path planning in a simulated dynamic world, from Python.

The names are the C++ library's (README.md, "Python module"):

    spec = dmiasim.load_scenario_file("scenarios/paper/fig7-crawler.yaml", {"seed": 3})
    sim = dmiasim.Simulation(dmiasim.compile(spec), planner=my_planner)  # or "astar", ...
    while sim.step():
        occupancy = sim.lattice          # a live NumPy view, no copy
    result = dmiasim.compare("scenarios/paper/fig7-crawler.yaml",
                             planners=["dmia", "astar", my_planner], seeds=range(1, 21))
    print(result.table())

A planner is any object with ``solve(request) -> PlanResult | [(x, y), ...] | None`` and
optionally ``reset(seed)`` (called before every run) and ``name``.
"""
import atexit as _atexit

from ._dmiasim import *  # noqa: F401,F403  (the extension; see help(dmiasim._dmiasim))
from ._dmiasim import __version__, HAVE_RENDER, _unregister_python_planners

if HAVE_RENDER:
    def render_frame(simulation, width_px=None, event=None):
        """The current frame as a (height, width, 3) uint8 array (a new renderer per call)."""
        return Renderer(simulation, width_px).render(simulation, event)

    def write_png(simulation, path, width_px=None, event=None):
        """Writes the current frame as PNG (a new renderer per call)."""
        Renderer(simulation, width_px).write_png(simulation, path, event)

# Registered Python planners hold Python objects: let them go while the interpreter still runs.
_atexit.register(_unregister_python_planners)
