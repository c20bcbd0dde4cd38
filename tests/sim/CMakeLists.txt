dmiasim_test(sim_sha256_test SOURCES sha256_test.cc DEPS dmiasim::sim_checks)
dmiasim_test(sim_expect_test SOURCES expect_test.cc DEPS dmiasim::sim_checks)
dmiasim_test(sim_simulation_test SOURCES simulation_test.cc DEPS dmiasim::sim)
dmiasim_test(sim_outputs_test SOURCES outputs_test.cc DEPS dmiasim::sim)
