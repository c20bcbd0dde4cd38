# The Python module's pytest files (one CTest test per file; test_example_ga.py runs the worked
# example examples/python/ga_planner.py) and, labelled bench, the binding's benchmarks (bench/python_planner_overhead.py, bench/python_step_overhead.py).
# Without the module (no pybind11, or the sanitizer build) one test reports the reason as skipped.
if(TARGET dmiasim_python)
  set(_py_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "DMIASIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET dmiasim)
    list(APPEND _py_env "DMIASIM_BINARY=$<TARGET_FILE:dmiasim>")
  endif()
  file(GLOB _py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
  foreach(t ${_py_tests})
    get_filename_component(n ${t} NAME_WE)
    # pytest exits 5 when it collects nothing: CTest counts that as a failure, as it should.
    add_test(NAME python/${n} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(python/${n} PROPERTIES ENVIRONMENT "${_py_env}" TIMEOUT 300)
  endforeach()
  add_test(NAME bench/python_planner_overhead
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_planner_overhead.py
      ${PROJECT_SOURCE_DIR}/scenarios/paper/fig7-crawler.yaml)
  set_tests_properties(bench/python_planner_overhead PROPERTIES ENVIRONMENT "${_py_env}" LABELS bench
    TIMEOUT 600)
else()
  add_test(NAME python/module_tests
    COMMAND ${CMAKE_COMMAND} -E echo "python tests skipped: ${DMIASIM_PYTHON_WHY}")
  set_tests_properties(python/module_tests PROPERTIES SKIP_REGULAR_EXPRESSION "skipped")
endif()
if(TARGET dmiasim_python)
  add_test(NAME bench/python_step_overhead
    COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/python_step_overhead.py
      ${PROJECT_SOURCE_DIR}/scenarios/paper/fig7-crawler.yaml)
  set_tests_properties(bench/python_step_overhead PROPERTIES ENVIRONMENT "${_py_env}" LABELS bench TIMEOUT 600)
endif()
