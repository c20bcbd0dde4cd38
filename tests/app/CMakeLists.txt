# The MovingAI loaders and `dmiasim scen`; scen_command.cc is linked in directly (no main()).
dmiasim_test(scen_test SOURCES scen_test.cc ${PROJECT_SOURCE_DIR}/src/app/scen_command.cc
  DEPS dmiasim::scenario dmiasim::planners dmiasim::lattice)
# `dmiasim run` through run_scenario(); run_command.cc is linked in directly (no main()).
dmiasim_test(app_run_test SOURCES run_test.cc ${PROJECT_SOURCE_DIR}/src/app/run_command.cc
  DEPS dmiasim::sim dmiasim::scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(app_run_test PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")
if(TARGET dmiasim_render)
  target_link_libraries(app_run_test PRIVATE dmiasim::render)
  target_compile_definitions(app_run_test PRIVATE DMIASIM_HAVE_RENDER=1)
endif()
# End-to-end tests of the real binary (forked and exec'd; tests/app/subprocess.h).
if(TARGET dmiasim)
  foreach(_t interrupt_test output_errors_test cli_corpus_test determinism_test paths_test robot_test hardening_test
          planning_interrupt_test progress_test)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${_t}.cc)
      dmiasim_test(app_${_t} SOURCES ${_t}.cc DEPS nlohmann_json::nlohmann_json dmiasim::sim)
      target_compile_definitions(app_${_t} PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
      add_dependencies(app_${_t} dmiasim)
    endif()
  endforeach()
  target_compile_definitions(app_progress_test PRIVATE DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# summary.json's derived fields recomputed from events.jsonl and trajectory.csv (the real binary).
if(TARGET dmiasim)
  dmiasim_test(app_summary_fields_test SOURCES summary_fields_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(app_summary_fields_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(app_summary_fields_test dmiasim)
endif()
