# `cmake --install` into a temporary prefix, then a small consumer project (consumer/) built with
# find_package(dmiasim) against it and run. Needs the whole build (every installed target).
add_test(NAME install/consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -DGENERATOR=${CMAKE_GENERATOR}
    -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/examples/static-map.yaml
    -DVERSION=${PROJECT_VERSION}
    -DWITH_RENDER=${DMIASIM_WITH_RENDER}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}" "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install/consumer_project PROPERTIES TIMEOUT 600)
