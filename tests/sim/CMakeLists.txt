dmiasim_test(sim_sha256_test SOURCES sha256_test.cc DEPS dmiasim::sim_checks)
dmiasim_test(sim_expect_test SOURCES expect_test.cc DEPS dmiasim::sim_checks)
