dmiasim_test(lattice_test SOURCES lattice_test.cc footprint_test.cc rasterise_test.cc pgm_test.cc DEPS dmiasim::lattice)
