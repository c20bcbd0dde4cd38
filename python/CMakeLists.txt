# The Python module dmiasim: python/dmiasim/ (the package) around the extension _dmiasim.
# Build tree: ${PROJECT_BINARY_DIR}/python is importable (PYTHONPATH=build/release/python).
# Install: ${DMIASIM_PYTHON_INSTALL_DIR}/dmiasim under the install prefix (cmake/DmiasimPython.cmake).
# NO_EXTRAS: no LTO (its serial link took minutes on 2 cores); hidden visibility set here instead.
pybind11_add_module(dmiasim_python MODULE NO_EXTRAS dmiasim_py.cc)
set_target_properties(dmiasim_python PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set_target_properties(dmiasim_python PROPERTIES OUTPUT_NAME _dmiasim
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/dmiasim)
target_link_libraries(dmiasim_python PRIVATE dmiasim::sim dmiasim::planners dmiasim::scenario dmiasim::model
  dmiasim::cost nlohmann_json::nlohmann_json dmiasim_warnings)
target_compile_definitions(dmiasim_python PRIVATE DMIASIM_VERSION="${PROJECT_VERSION}")
if(TARGET dmiasim_render)
  target_link_libraries(dmiasim_python PRIVATE dmiasim::render)
  target_compile_definitions(dmiasim_python PRIVATE DMIASIM_HAVE_RENDER=1)
endif()
# The pure-Python part, copied next to the extension at build time.
set(_py_files dmiasim/__init__.py)
foreach(f ${_py_files})
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND _py_out ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(dmiasim_python_files ALL DEPENDS ${_py_out})
add_dependencies(dmiasim_python dmiasim_python_files)
install(TARGETS dmiasim_python LIBRARY DESTINATION ${DMIASIM_PYTHON_INSTALL_DIR}/dmiasim COMPONENT python)
install(FILES ${_py_files} DESTINATION ${DMIASIM_PYTHON_INSTALL_DIR}/dmiasim COMPONENT python)
