# Google Benchmark targets, one per concern. Run: build/release/bench/<name> (see README).
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
foreach(src ${_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  set(deps_var DMIASIM_BENCH_DEPS_${name})
  include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.deps.cmake OPTIONAL)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE ${${deps_var}} benchmark::benchmark dmiasim_warnings)
endforeach()
