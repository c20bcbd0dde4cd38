# `cmake --install` into a temporary prefix, then a small consumer project (consumer/) and the C++
# planner plugin example (examples/cpp-planner) built with find_package(dmiasim) against it and run. Needs the whole build (every installed target).
# The consumer is built with the same compiler and sanitizer flags as the libraries it links:
# DMIASIM_FUZZ (the asan preset) adds them per directory, not in CMAKE_CXX_FLAGS.
set(_consumer_cxx_flags "${CMAKE_CXX_FLAGS}")
set(_consumer_link_flags "${CMAKE_EXE_LINKER_FLAGS}")
if(DMIASIM_FUZZ)
  string(APPEND _consumer_cxx_flags " -fsanitize=address,undefined")
  string(APPEND _consumer_link_flags " -fsanitize=address,undefined")
endif()
add_test(NAME install/consumer_project
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
    -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
    -DPLUGIN_SRC=${PROJECT_SOURCE_DIR}/examples/cpp-planner
    -DPLUGIN_BUILD=${CMAKE_CURRENT_BINARY_DIR}/cpp-planner-build
    -DPLUGIN_SCENARIO=${PROJECT_SOURCE_DIR}/scenarios/paper/fig7-crawler.yaml
    -DGENERATOR=${CMAKE_GENERATOR}
    -DSCENARIO=${PROJECT_SOURCE_DIR}/scenarios/examples/static-map.yaml
    -DVERSION=${PROJECT_VERSION}
    -DWITH_RENDER=${DMIASIM_WITH_RENDER}
    -DWITH_PYTHON=${DMIASIM_PYTHON} "-DPYTHON=${Python_EXECUTABLE}" "-DPYTHON_DIR=${DMIASIM_PYTHON_INSTALL_DIR}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DCXX_FLAGS=${_consumer_cxx_flags}" "-DLINKER_FLAGS=${_consumer_link_flags}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install/consumer_project PROPERTIES TIMEOUT 600)

# The README's Python install (a venv, pip install --no-build-isolation, pip wheel) and the module's
# pytest files run from that venv outside the source tree. Skipped by name when no venv can be made.
if(TARGET dmiasim_python)
  set(_venv_binary "")
  if(TARGET dmiasim)
    set(_venv_binary $<TARGET_FILE:dmiasim>)
  endif()
  add_test(NAME install/python_venv
    COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python_venv_test.py ${PROJECT_SOURCE_DIR}
      ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python-venv ${_venv_binary})
  set_tests_properties(install/python_venv PROPERTIES TIMEOUT 900 SKIP_REGULAR_EXPRESSION "skipped: "
    RESOURCE_LOCK dmiasim_build_tree)
endif()
