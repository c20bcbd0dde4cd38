# Image files: the PNG writer and reader (the only user of libpng and libdeflate) and the PGM/PPM map reader.
dmiasim_module(image SOURCES frame_deflate.cc png.cc pnm.cc DEPS dmiasim::core PRIVATE_DEPS PNG::PNG PkgConfig::LIBDEFLATE)
