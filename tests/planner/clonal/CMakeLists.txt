dmiasim_test(clonal_test SOURCES antibody_test.cc walk_test.cc operators_test.cc dmia_test.cc dmia_repair_test.cc ais_test.cc ablation_test.cc
  DEPS dmiasim::planner_clonal dmiasim::planner_astar dmiasim::lattice dmiasim::cost dmiasim::core)
# Eq. 4's clone counts pinned without ties, and the crossover and Step 6 parameters acting on the
# search (tests/mutants: a bug in either is caught here).
dmiasim_test(clonal_steps_test SOURCES clone_counts_test.cc parameters_test.cc params_test.cc
  DEPS dmiasim::planner_clonal dmiasim::planner_astar dmiasim::lattice dmiasim::cost dmiasim::core)
# The rules through the real binary (forked and exec'd; tests/app/subprocess.h).
if(TARGET dmiasim)
  dmiasim_test(clonal_run_test SOURCES clonal_run_test.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(clonal_run_test PRIVATE DMIASIM_BINARY="$<TARGET_FILE:dmiasim>")
  add_dependencies(clonal_run_test dmiasim)
endif()
# The counting rules (evaluation and generation caps, fallbacks) pinned to exact numbers; small and
# fast, so the mutants of those rules rebuild and run this binary only.
dmiasim_test(clonal_counting_test SOURCES counting_rules_test.cc
  DEPS dmiasim::planner_clonal dmiasim::planner_astar dmiasim::lattice dmiasim::cost dmiasim::core)
