# render/scene (no GL), render/gl (OSMesa, the only GL includer), render/image (libpng).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/module.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/module.cmake)
endif()
