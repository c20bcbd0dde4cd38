dmiasim_test(render_scene_test SOURCES scene_test.cc font_test.cc tessellate_test.cc
  DEPS dmiasim::render_scene dmiasim::render_samples)
dmiasim_test(render_image_test SOURCES png_test.cc DEPS dmiasim::render_image)
if(TARGET dmiasim_render)
  dmiasim_test(render_gl_test SOURCES backend_test.cc frame_renderer_test.cc golden_test.cc
    DEPS dmiasim::render dmiasim::render_samples)
endif()
