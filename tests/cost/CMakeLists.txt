dmiasim_test(cost_test SOURCES cost_test.cc DEPS dmiasim::cost)
dmiasim_test(clearance_band_test SOURCES clearance_band_test.cc DEPS dmiasim::cost dmiasim::lattice)
