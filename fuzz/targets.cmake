# The fuzz targets (every fuzz/fuzz_<name>.cc) and what each links; shared by fuzz/CMakeLists.txt
# (the libFuzzer builds) and tests/fuzz/CMakeLists.txt (the corpus replay tests).
file(GLOB _fuzz_sources RELATIVE ${CMAKE_CURRENT_LIST_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/fuzz_*.cc)
set(DMIASIM_FUZZ_TARGETS "")
foreach(f ${_fuzz_sources})
  string(REGEX REPLACE "^fuzz_(.*)\\.cc$" "\\1" _t "${f}")
  list(APPEND DMIASIM_FUZZ_TARGETS ${_t})
  set(DMIASIM_FUZZ_DEPS_${_t} dmiasim::scenario dmiasim::model dmiasim::image)
endforeach()
set(DMIASIM_FUZZ_DEPS_simulate dmiasim::sim dmiasim::planners dmiasim::scenario dmiasim::model)
# The scenario loader takes its planner names and sections from the registry.
set(DMIASIM_FUZZ_DEPS_scenario dmiasim::planners dmiasim::scenario dmiasim::model dmiasim::image)
