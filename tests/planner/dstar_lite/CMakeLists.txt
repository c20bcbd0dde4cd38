dmiasim_test(dstar_lite_test SOURCES dstar_lite_test.cc DEPS dmiasim::planner_dstar_lite dmiasim::planner_astar dmiasim::core)
