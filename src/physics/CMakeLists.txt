dmiasim_module(physics SOURCES world.cc DEPS dmiasim::model dmiasim::lattice PRIVATE_DEPS box2d::box2d)
