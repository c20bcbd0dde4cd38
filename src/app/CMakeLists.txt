# The dmiasim command line. Built only once the modules it needs exist.
if(TARGET dmiasim_sim AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
  file(GLOB _app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
  add_executable(dmiasim ${_app_sources})
  target_link_libraries(dmiasim PRIVATE dmiasim::sim dmiasim::scenario dmiasim::planners
    CLI11::CLI11 nlohmann_json::nlohmann_json dmiasim_warnings)
  if(TARGET dmiasim_render)
    target_link_libraries(dmiasim PRIVATE dmiasim::render)
    target_compile_definitions(dmiasim PRIVATE DMIASIM_HAVE_RENDER=1)
  endif()
  target_compile_definitions(dmiasim PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")
endif()
