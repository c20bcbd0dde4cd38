dmiasim_test(compare_test SOURCES compare_test.cc DEPS dmiasim::study dmiasim::sim nlohmann_json::nlohmann_json)
# EvaluationBudgetedPlanner and the work counters of aggregate().
dmiasim_test(compare_budget_test SOURCES budget_test.cc DEPS dmiasim::study dmiasim::sim)
# `dmiasim compare` through run_compare_command(); compare_command.cc is linked in directly (no main()).
dmiasim_test(app_compare_test SOURCES compare_command_test.cc ${PROJECT_SOURCE_DIR}/src/app/compare_command.cc
  DEPS dmiasim::study dmiasim::sim dmiasim::scenario CLI11::CLI11 nlohmann_json::nlohmann_json)
# --equal-evaluations and the counters through the real binary and its compare.json.
if(TARGET dmiasim)
  dmiasim_test(compare_equal_evaluations_test SOURCES equal_evaluations_test.cc
    DEPS dmiasim::core nlohmann_json::nlohmann_json)
  target_compile_definitions(compare_equal_evaluations_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(compare_equal_evaluations_test dmiasim)
endif()
# compare under damage: an unwritable --out before any run, SIGINT/SIGTERM mid-comparison.
if(TARGET dmiasim)
  dmiasim_test(compare_damage_test SOURCES damage_test.cc DEPS dmiasim::core nlohmann_json::nlohmann_json)
  target_compile_definitions(compare_damage_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(compare_damage_test dmiasim)
endif()
# compare.json's rows and compare.csv recomputed from the runs; AIS-PP's exact budget use.
if(TARGET dmiasim)
  dmiasim_test(compare_derived_rows_test SOURCES derived_rows_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(compare_derived_rows_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(compare_derived_rows_test dmiasim)
endif()
# compare --jobs N through the real binary: compare.json as --jobs 1 writes it, wall times apart.
if(TARGET dmiasim)
  dmiasim_test(compare_jobs_test SOURCES jobs_test.cc DEPS dmiasim::core nlohmann_json::nlohmann_json)
  target_compile_definitions(compare_jobs_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(compare_jobs_test dmiasim)
endif()
