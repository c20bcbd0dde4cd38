# The frame renderer, in four libraries so each third-party library has one owner:
#   render_scene  Model + Snapshot -> shapes -> triangles, the font, the frame layout (no GL)
#   render_image  PNG write/read (wrapping dmiasim::image, the only libpng user) and golden compares
#   render_gl     the OSMesa backend (the only includer of GL/OSMesa headers; never libGL)
#   render        make_frame_renderer, the glue the simulation links
# Only headers of model/sim/physics are used; the scene links the scenario module for the obstacle
# kind registry (a body's colour is its kind's) and the planner registry, which answers which
# planners get the danger area's R label (planner_draws_danger_area).
dmiasim_module(render_scene
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/scene/font.cc ${CMAKE_CURRENT_LIST_DIR}/scene/layout.cc
          ${CMAKE_CURRENT_LIST_DIR}/scene/scene.cc ${CMAKE_CURRENT_LIST_DIR}/scene/tessellate.cc
  DEPS dmiasim::scenario dmiasim::lattice dmiasim::image dmiasim::core dmiasim::planners)
# FreeType: render/scene/font.cc is its only includer; without it the bitmap font draws the text.
if(Freetype_FOUND)
  target_link_libraries(dmiasim_render_scene PRIVATE Freetype::Freetype)
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/scene/font.cc PROPERTIES COMPILE_DEFINITIONS DMIASIM_HAVE_FREETYPE=1)
endif()
dmiasim_module(render_image
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/image/png.cc ${CMAKE_CURRENT_LIST_DIR}/image/compare.cc
  DEPS dmiasim::image dmiasim::core)
# libOSMesa is dlopen()ed at the first context (gl/osmesa_backend.cc), not linked: only its headers.
dmiasim_module(render_gl
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/gl/osmesa_backend.cc
  DEPS dmiasim::render_scene PRIVATE_DEPS ${CMAKE_DL_LIBS})
target_include_directories(dmiasim_render_gl PRIVATE
  $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>)
dmiasim_module(render
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/frame_renderer.cc
  DEPS dmiasim::render_scene dmiasim::render_image dmiasim::render_gl)
# Hand-made frames for the tests, the golden image and the benchmark; not linked by the app.
dmiasim_module(render_samples TEST_ONLY
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/samples/samples.cc
  DEPS dmiasim::lattice dmiasim::core)
