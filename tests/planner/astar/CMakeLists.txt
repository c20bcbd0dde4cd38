dmiasim_test(astar_test SOURCES astar_test.cc DEPS dmiasim::planner_astar dmiasim::core)
dmiasim_test(astar_heuristic_test SOURCES heuristic_test.cc DEPS dmiasim::planner_astar dmiasim::core)
