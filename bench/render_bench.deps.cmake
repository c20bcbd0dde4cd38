set(DMIASIM_BENCH_DEPS_render_bench dmiasim::render dmiasim::render_samples dmiasim::sim dmiasim::scenario)
# BM_Fig7Run reads scenarios/paper/fig7-crawler.yaml from the source tree.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/render_bench.cc PROPERTIES
  COMPILE_DEFINITIONS DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
