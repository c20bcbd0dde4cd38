# The Python module dmiasim: python/dmiasim/ (the package) around the extension _dmiasim, built
# from python/src/ (one file per area, binding.h lists them).
# Build tree: ${PROJECT_BINARY_DIR}/python is importable (PYTHONPATH=build/release/python).
# Install: ${DMIASIM_PYTHON_INSTALL_DIR}/dmiasim under the install prefix (cmake/DmiasimPython.cmake);
# pip (setup.py at the top level) drives this build and packs the same files into a wheel.
# NO_EXTRAS: no LTO (its serial link took minutes on 2 cores); hidden visibility set here instead.
pybind11_add_module(dmiasim_python MODULE NO_EXTRAS
  src/common.cc src/values.cc src/planners.cc src/sim.cc src/compare.cc src/render.cc src/module.cc)
set_target_properties(dmiasim_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set_target_properties(dmiasim_python PROPERTIES OUTPUT_NAME _dmiasim
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/dmiasim)
target_include_directories(dmiasim_python PRIVATE src)
target_link_libraries(dmiasim_python PRIVATE dmiasim::study dmiasim::sim dmiasim::planners dmiasim::scenario dmiasim::model
  dmiasim::cost nlohmann_json::nlohmann_json dmiasim_warnings)
target_compile_definitions(dmiasim_python PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")
if(TARGET dmiasim_render)
  target_link_libraries(dmiasim_python PRIVATE dmiasim::render)
  target_compile_definitions(dmiasim_python PRIVATE DMIASIM_HAVE_RENDER=1)
endif()
# The pure-Python part and the scenarios the package ships (dmiasim.scenarios_dir()), copied next
# to the extension at build time.
set(_py_files dmiasim/__init__.py dmiasim/__init__.pyi dmiasim/_dmiasim.pyi dmiasim/py.typed)
foreach(f ${_py_files})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND _py_out ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
file(GLOB_RECURSE _scenario_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/scenarios
  ${PROJECT_SOURCE_DIR}/scenarios/*)
foreach(f ${_scenario_files})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/dmiasim/scenarios/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${PROJECT_SOURCE_DIR}/scenarios/${f} ${PROJECT_BINARY_DIR}/python/dmiasim/scenarios/${f}
    DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/${f})
  list(APPEND _py_out ${PROJECT_BINARY_DIR}/python/dmiasim/scenarios/${f})
endforeach()
add_custom_target(dmiasim_python_files ALL DEPENDS ${_py_out})
add_dependencies(dmiasim_python dmiasim_python_files)
# Installed from the build tree's package folder, which holds the extension only once it is built:
# OPTIONAL, so `cmake --install` right after building just the CLI (tools/demo) installs the rest.
install(DIRECTORY ${PROJECT_BINARY_DIR}/python/dmiasim/ DESTINATION ${DMIASIM_PYTHON_INSTALL_DIR}/dmiasim
  COMPONENT python OPTIONAL PATTERN "__pycache__" EXCLUDE)
