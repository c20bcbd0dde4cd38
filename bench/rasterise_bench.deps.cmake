set(DMIASIM_BENCH_DEPS_rasterise_bench dmiasim::lattice dmiasim::core)
