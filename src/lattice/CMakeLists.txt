dmiasim_module(lattice SOURCES lattice.cc footprint.cc rasterise.cc pgm.cc DEPS dmiasim::core)
