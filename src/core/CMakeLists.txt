dmiasim_module(core SOURCES error.cc rng.cc DEPS Eigen3::Eigen)
