dmiasim_test(core_test SOURCES rng_test.cc error_test.cc number_text_test.cc DEPS dmiasim::core)
