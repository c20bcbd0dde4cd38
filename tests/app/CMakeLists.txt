# The MovingAI loaders and `dmiasim scen`; scen_command.cc is linked in directly (no main()).
dmiasim_test(scen_test SOURCES scen_test.cc ${PROJECT_SOURCE_DIR}/src/app/scen_command.cc
  DEPS dmiasim::scenario dmiasim::planner_astar dmiasim::lattice)
