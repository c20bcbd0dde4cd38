dmiasim_test(physics_world_test SOURCES world_test.cc DEPS dmiasim::physics)
dmiasim_test(physics_scenarios_test SOURCES scenarios_test.cc DEPS dmiasim::physics dmiasim::scenario dmiasim::planners)
