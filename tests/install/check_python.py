"""Imports the installed dmiasim package (PYTHONPATH = the prefix's site-packages) and runs a scenario."""
import sys

import dmiasim

sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(sys.argv[1])))
print(dmiasim.__file__, sim.run()["outcome"])
