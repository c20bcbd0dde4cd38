dmiasim_module(physics SOURCES world.cc static_walls.cc DEPS dmiasim::model dmiasim::lattice PRIVATE_DEPS box2d::box2d)
