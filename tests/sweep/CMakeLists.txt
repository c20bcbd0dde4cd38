# Mirrors src/sweep: the grid, the results file, the report and the sweep engine.
dmiasim_test(sweep_grid_test SOURCES grid_test.cc DEPS dmiasim::sweep)
dmiasim_test(sweep_results_test SOURCES results_test.cc DEPS dmiasim::sweep)
dmiasim_test(sweep_report_test SOURCES report_test.cc DEPS dmiasim::sweep)
dmiasim_test(sweep_report_counts_test SOURCES report_counts_test.cc DEPS dmiasim::sweep)
dmiasim_test(sweep_engine_test SOURCES sweep_test.cc DEPS dmiasim::sweep)

if(TARGET dmiasim)
  # The dmiasim binary itself: SIGINT/SIGTERM sent to a running `dmiasim sweep`, then a resume.
  dmiasim_test(sweep_interrupt_test SOURCES interrupt_test.cc DEPS dmiasim::sweep)
  target_compile_definitions(sweep_interrupt_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(sweep_interrupt_test dmiasim)

  # `dmiasim report` and `dmiasim sweep` on damaged folders, hostile destinations and changed inputs.
  dmiasim_test(sweep_report_damage_test SOURCES report_damage_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(sweep_report_damage_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(sweep_report_damage_test dmiasim)
  dmiasim_test(sweep_resume_damage_test SOURCES resume_damage_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(sweep_resume_damage_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(sweep_resume_damage_test dmiasim)

  # Sharding with GNU parallel: the union of --shard K/3 equals the unsharded sweep.
  # The script exits 77 (skipped) when /usr/bin/parallel is absent.
  add_test(NAME sweep/shards_with_gnu_parallel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/shard_parallel_test.sh $<TARGET_FILE:dmiasim>
      ${PROJECT_SOURCE_DIR}/scenarios/examples/crawler.yaml ${CMAKE_CURRENT_BINARY_DIR}/shard_parallel)
  set_tests_properties(sweep/shards_with_gnu_parallel PROPERTIES SKIP_RETURN_CODE 77)

  # tools/plot on a real sweep with damage added (Debian's python3 carries NumPy and matplotlib).
  if(EXISTS /usr/bin/python3)
    add_test(NAME tools/plot
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py ${PROJECT_SOURCE_DIR}/tools/plot
        $<TARGET_FILE:dmiasim> ${CMAKE_CURRENT_BINARY_DIR}/plot_test ${PROJECT_SOURCE_DIR}/scenarios/examples/crawler.yaml)
  endif()

  # Peak memory and time of `dmiasim report` on a large results file (labelled bench; small here,
  # --lines 50000 by hand: README, Benchmarks).
  if(EXISTS /usr/bin/time AND EXISTS /usr/bin/python3)
    add_test(NAME bench/report_memory
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/bench/report_memory.py $<TARGET_FILE:dmiasim>
        ${PROJECT_SOURCE_DIR}/scenarios/examples/bouncing.yaml --lines 2000)
    set_tests_properties(bench/report_memory PROPERTIES LABELS bench)
  endif()

  # Every subcommand answers --help with exit 0 and a usage line; --version prints the version.
  add_test(NAME app/help_on_every_subcommand
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/help_test.sh $<TARGET_FILE:dmiasim> ${PROJECT_VERSION})
endif()

# `dmiasim report` through run_report_command(); report_command.cc is linked in directly (no main()).
dmiasim_test(sweep_report_command_test SOURCES report_command_test.cc ${PROJECT_SOURCE_DIR}/src/app/report_command.cc
  DEPS dmiasim::sweep CLI11::CLI11)

# Resume identity for every kind of input file a scenario or a --set value can name.
if(TARGET dmiasim)
  dmiasim_test(sweep_resume_identity_test SOURCES resume_identity_test.cc)
  target_compile_definitions(sweep_resume_identity_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(sweep_resume_identity_test dmiasim)
  # `dmiasim report`'s CSV and Markdown recomputed from results.jsonl.
  dmiasim_test(sweep_report_fields_test SOURCES report_fields_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(sweep_report_fields_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(sweep_report_fields_test dmiasim)
endif()
