dmiasim_module(model SOURCES model.cc DEPS dmiasim::scenario dmiasim::lattice)
