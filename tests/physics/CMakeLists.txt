dmiasim_test(physics_world_test SOURCES world_test.cc DEPS dmiasim::physics)
