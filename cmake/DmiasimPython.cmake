# Finds the interpreter and pybind11 for the Python module (python/). Sets DMIASIM_PYTHON_OK and
# DMIASIM_PYTHON_WHY (why not, for the configure log and the skipped tests).
#
# The interpreter: Python_EXECUTABLE when given; else the first `python3` on PATH that can import
# numpy, else /usr/bin/python3 (the Debian interpreter tools/setup installs python3-numpy and
# python3-pytest for). A pyenv or venv python3 earlier on PATH may lack numpy.
set(DMIASIM_PYTHON_OK OFF)
set(DMIASIM_PYTHON_WHY "")
if(NOT Python_EXECUTABLE)
  find_program(_dmiasim_path_python python3)
  foreach(_cand ${_dmiasim_path_python} /usr/bin/python3)
    if(EXISTS "${_cand}")
      execute_process(COMMAND "${_cand}" -c "import numpy" RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(Python_EXECUTABLE "${_cand}" CACHE FILEPATH "The Python interpreter of the dmiasim module")
        break()
      endif()
    endif()
  endforeach()
endif()
if(NOT Python_EXECUTABLE)
  set(DMIASIM_PYTHON_WHY "no python3 with numpy found (tools/setup installs python3-numpy)")
  return()
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module QUIET)
if(NOT Python_FOUND)
  set(DMIASIM_PYTHON_WHY "${Python_EXECUTABLE}: no development headers (python3-dev)")
  return()
endif()
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  set(DMIASIM_PYTHON_WHY "pybind11 not found (tools/setup installs pybind11-dev)")
  return()
endif()
# Where `cmake --install` puts the package: the interpreter's site-packages, as a path relative to
# CMAKE_INSTALL_PREFIX when it lies under it (so `cmake --install --prefix DIR` stays inside DIR),
# else lib/pythonX.Y/site-packages under the prefix.
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_path('platlib'))"
  OUTPUT_VARIABLE _platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
file(RELATIVE_PATH _rel "${CMAKE_INSTALL_PREFIX}" "${_platlib}")
if(_rel MATCHES "^\\.\\." OR IS_ABSOLUTE "${_rel}" OR _rel STREQUAL "")
  set(_rel "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages")
endif()
set(DMIASIM_PYTHON_INSTALL_DIR "${_rel}" CACHE STRING
  "Where cmake --install puts the dmiasim Python package (relative: under the install prefix)")
set(DMIASIM_PYTHON_OK ON)
