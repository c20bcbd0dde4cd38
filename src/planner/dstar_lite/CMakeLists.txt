dmiasim_module(planner_dstar_lite SOURCES dstar_lite.cc DEPS dmiasim::planner)
