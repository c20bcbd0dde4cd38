# The repository folder (scenarios/examples and, beside it, ../shared/data/ros-maps).
add_library(dmiasim_real_maps_bench_paths INTERFACE)
target_compile_definitions(dmiasim_real_maps_bench_paths INTERFACE DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(DMIASIM_BENCH_DEPS_real_maps_bench dmiasim::sim dmiasim::scenario dmiasim::model dmiasim::lattice
  dmiasim_real_maps_bench_paths)
