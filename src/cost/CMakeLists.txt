dmiasim_module(cost SOURCES cost.cc DEPS dmiasim::lattice)
