dmiasim_test(image_test SOURCES pnm_test.cc png_map_test.cc DEPS dmiasim::image)
