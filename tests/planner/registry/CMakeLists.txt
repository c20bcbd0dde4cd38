# The planner registry (src/planner/factory.*): planners added at run time, how the loop, the loader
# helpers and the compare engine see them, and PlannerError ending a run.
if(TARGET dmiasim_app)
  # With dmiasim::app: `run --planner NAME` of a registered planner through run_scenario().
  dmiasim_test(planner_registry_test SOURCES registry_test.cc DEPS dmiasim::study dmiasim::sim dmiasim::planners dmiasim::app)
  target_compile_definitions(planner_registry_test PRIVATE DMIASIM_TEST_RUN_COMMAND=1)
else()
  dmiasim_test(planner_registry_test SOURCES registry_test.cc DEPS dmiasim::study dmiasim::sim dmiasim::planners)
endif()
# What each planner's registry entry states, and the loop, the sweep grid and the loader reading it.
dmiasim_test(planner_entries_test SOURCES entries_test.cc DEPS dmiasim::sweep dmiasim::sim dmiasim::planners)
# The docs tables of the planners (scenarios/README.md, README.md) against the registry's.
dmiasim_test(planner_tables_test SOURCES tables_test.cc DEPS dmiasim::planners)
