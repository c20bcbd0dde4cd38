dmiasim_module(planner_astar SOURCES astar.cc DEPS dmiasim::planner)
