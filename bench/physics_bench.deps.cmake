set(DMIASIM_BENCH_DEPS_physics_bench dmiasim::physics dmiasim::model dmiasim::lattice dmiasim::core)
