"""Imports the installed dmiasim package (PYTHONPATH = the prefix's site-packages) and runs a scenario."""
import sys

import dmiasim

sim = dmiasim.Simulation(dmiasim.compile(dmiasim.load_scenario_file(sys.argv[1])))
outcome = sim.run()["outcome"]
# The shipped scenarios run from the installed package too.
shipped = dmiasim.Simulation(dmiasim.scenario_path("paper/fig7-crawler.yaml")).run()["outcome"]
print(dmiasim.__file__, outcome if shipped == "reached" else "shipped fig7: " + shipped)
