set(DMIASIM_BENCH_DEPS_sim_bench dmiasim::sim)
