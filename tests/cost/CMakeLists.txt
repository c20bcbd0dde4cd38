dmiasim_test(cost_test SOURCES cost_test.cc DEPS dmiasim::cost)
