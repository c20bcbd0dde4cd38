# The clonal planners: shared machinery (antibodies, operators, Steps 3-7), DMIA-PP, AIS-PP and
# the dmia-repair hybrid.
dmiasim_module(planner_clonal SOURCES params.cc antibody.cc walk.cc operators.cc clonal_search.cc dmia.cc dmia_repair.cc ais.cc
  DEPS dmiasim::planner dmiasim::planner_astar dmiasim::lattice)
