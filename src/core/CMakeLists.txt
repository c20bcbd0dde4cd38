dmiasim_module(core SOURCES error.cc interrupt.cc number_text.cc polygon.cc rng.cc DEPS Eigen3::Eigen)
