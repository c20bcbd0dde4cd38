# The dmiasim command line. Built only once the modules it needs exist.
# The subcommands (everything but main.cc) are the library dmiasim::app, installed with the
# package, so a program that registers its own planner (examples/cpp-planner) can offer the same
# `run` and `compare` subcommands (add_run_command, add_compare_command, ...).
if(TARGET dmiasim_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  list(REMOVE_ITEM _app_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  set(_app_deps dmiasim::study dmiasim::sim dmiasim::scenario dmiasim::planners CLI11::CLI11 nlohmann_json::nlohmann_json)
  if(TARGET dmiasim_sweep)
    list(APPEND _app_deps dmiasim::sweep)
  endif()
  if(TARGET dmiasim_render)
    list(APPEND _app_deps dmiasim::render)
  endif()
  dmiasim_module(app SOURCES ${_app_sources} DEPS ${_app_deps})
  if(TARGET dmiasim_render)
    target_compile_definitions(dmiasim_app PRIVATE DMIASIM_HAVE_RENDER=1)
  endif()
  target_compile_definitions(dmiasim_app PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")

  add_executable(dmiasim main.cc)
  target_link_libraries(dmiasim PRIVATE dmiasim::app dmiasim_warnings)
  if(TARGET dmiasim_render)
    target_compile_definitions(dmiasim PRIVATE DMIASIM_HAVE_RENDER=1)
  endif()
  target_compile_definitions(dmiasim PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")
endif()
