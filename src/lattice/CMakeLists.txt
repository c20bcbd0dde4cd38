dmiasim_module(lattice SOURCES lattice.cc rasterise.cc pgm.cc DEPS dmiasim::core)
