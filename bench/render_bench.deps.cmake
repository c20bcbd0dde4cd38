set(DMIASIM_BENCH_DEPS_render_bench dmiasim::render dmiasim::render_samples)
