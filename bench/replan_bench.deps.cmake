set(DMIASIM_BENCH_DEPS_replan_bench dmiasim::sim dmiasim::scenario dmiasim::model dmiasim::planners dmiasim::planner_dstar_lite dmiasim::planner_astar)
