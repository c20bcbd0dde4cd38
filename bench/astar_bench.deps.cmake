set(DMIASIM_BENCH_DEPS_astar_bench dmiasim::planner_astar dmiasim::lattice dmiasim::core)
