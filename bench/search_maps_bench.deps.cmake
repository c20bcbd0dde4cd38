# The shared data folder and the dmiasim binary, as compile-time defaults (the environment
# variables DMIASIM_MOVINGAI_DIR, DMIASIM_ROS_MAPS_DIR and DMIASIM_BIN override them).
add_library(dmiasim_search_maps_bench_paths INTERFACE)
target_compile_definitions(dmiasim_search_maps_bench_paths INTERFACE
  DMIASIM_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  DMIASIM_BIN_DEFAULT="$<$<TARGET_EXISTS:dmiasim>:$<TARGET_FILE:dmiasim>>")
set(DMIASIM_BENCH_DEPS_search_maps_bench dmiasim::planner_astar dmiasim::planner_dstar_lite dmiasim::scenario
  dmiasim::lattice dmiasim::core dmiasim_search_maps_bench_paths)
