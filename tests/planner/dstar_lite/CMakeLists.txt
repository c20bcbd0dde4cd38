dmiasim_test(dstar_lite_test SOURCES dstar_lite_test.cc DEPS dmiasim::planner_dstar_lite dmiasim::planner_astar dmiasim::core)
dmiasim_test(key_queue_test SOURCES key_queue_test.cc DEPS dmiasim::planner_dstar_lite dmiasim::core)
