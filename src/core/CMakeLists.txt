dmiasim_module(core SOURCES error.cc interrupt.cc rng.cc DEPS Eigen3::Eigen)
