# The clonal planners: shared machinery (antibodies, operators, Steps 3-7), DMIA-PP and AIS-PP.
dmiasim_module(planner_clonal SOURCES antibody.cc operators.cc clonal_search.cc dmia.cc ais.cc
  DEPS dmiasim::planner dmiasim::planner_astar dmiasim::scenario)
