dmiasim_test(astar_test SOURCES astar_test.cc DEPS dmiasim::planner_astar dmiasim::core)
dmiasim_test(astar_heuristic_test SOURCES heuristic_test.cc DEPS dmiasim::planner_astar dmiasim::core)
# nav2's inflation band through the real binary (forked and exec'd; tests/app/subprocess.h).
if(TARGET dmiasim)
  dmiasim_test(inflation_band_run_test SOURCES inflation_band_run_test.cc DEPS dmiasim::scenario nlohmann_json::nlohmann_json)
  target_include_directories(inflation_band_run_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
  target_compile_definitions(inflation_band_run_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(inflation_band_run_test dmiasim)
endif()
