set(DMIASIM_BENCH_DEPS_dmia_bench dmiasim::planner_clonal dmiasim::planner_astar dmiasim::planner_dstar_lite dmiasim::lattice dmiasim::core)
