dmiasim_test(render_scene_test SOURCES scene_test.cc font_test.cc tessellate_test.cc
  DEPS dmiasim::render_scene dmiasim::render_samples)
dmiasim_test(render_image_test SOURCES png_test.cc DEPS dmiasim::render_image)
if(TARGET dmiasim_render)
  dmiasim_test(render_gl_test SOURCES backend_test.cc frame_renderer_test.cc golden_test.cc
    DEPS dmiasim::render dmiasim::render_samples)
endif()
# Frames of real runs: a golden per paper scenario and byte-identical reruns (simulation API).
if(TARGET dmiasim_render AND TARGET dmiasim_sim)
  dmiasim_test(render_scenario_frames_test SOURCES scenario_frames_test.cc
    DEPS dmiasim::render dmiasim::sim dmiasim::scenario)
endif()
# The dmiasim binary as a child process: frame-size flags, reruns, a failing OSMesa.
if(TARGET dmiasim_render AND TARGET dmiasim)
  dmiasim_test(render_run_frames_test SOURCES run_frames_test.cc DEPS dmiasim::render_image dmiasim::render_scene)
  target_compile_definitions(render_run_frames_test PRIVATE DMIASIM_BIN="$<TARGET_FILE:dmiasim>")
  add_dependencies(render_run_frames_test dmiasim)
endif()
