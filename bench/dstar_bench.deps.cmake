set(DMIASIM_BENCH_DEPS_dstar_bench dmiasim::planner_dstar_lite dmiasim::planner_astar dmiasim::lattice dmiasim::core)
