# The planner registry (src/planner/factory.*): planners added at run time, how the loop, the loader
# helpers and the compare engine see them, and PlannerError ending a run.
dmiasim_test(planner_registry_test SOURCES registry_test.cc DEPS dmiasim::sim dmiasim::planners)
