# cmake -P: install the build tree into a fresh prefix, check what landed there, then configure,
# build and run tests/install/consumer against the installed package only.
# -D BUILD_DIR PREFIX CONSUMER_SRC CONSUMER_BUILD PLUGIN_SRC PLUGIN_BUILD PLUGIN_SCENARIO GENERATOR
#    WITH_PYTHON PYTHON PYTHON_DIR SCENARIO VERSION WITH_RENDER CXX_COMPILER CXX_FLAGS
#    LINKER_FLAGS
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}" "${PLUGIN_BUILD}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
endfunction()

run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}")

foreach(f bin/dmiasim include/dmiasim/core/error.h include/dmiasim/cost/cost.h include/dmiasim/sweep/sweep.h
          include/dmiasim/sim/simulation.h)
  if(NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
file(GLOB cfg "${PREFIX}/lib*/cmake/dmiasim/dmiasimConfig.cmake")
file(GLOB libs "${PREFIX}/lib*/libdmiasim_*.a")
if(NOT cfg)
  message(FATAL_ERROR "no dmiasimConfig.cmake under ${PREFIX}/lib*/cmake/dmiasim")
endif()
foreach(lib core scenario model lattice cost planner planners physics sim study sweep app)
  if(NOT "${libs}" MATCHES "libdmiasim_${lib}\\.a")
    message(FATAL_ERROR "library libdmiasim_${lib}.a not installed (have: ${libs})")
  endif()
endforeach()

# The Python package lands in the interpreter's site-packages under the prefix and imports from there.
if(WITH_PYTHON)
  file(GLOB pymod "${PREFIX}/${PYTHON_DIR}/dmiasim/_dmiasim*.so")
  if(NOT pymod OR NOT EXISTS "${PREFIX}/${PYTHON_DIR}/dmiasim/__init__.py")
    message(FATAL_ERROR "the Python package is not installed in ${PREFIX}/${PYTHON_DIR}/dmiasim")
  endif()
  foreach(f py.typed __init__.pyi _dmiasim.pyi scenarios/paper/fig7-crawler.yaml scenarios/maps/office.yaml)
    if(NOT EXISTS "${PREFIX}/${PYTHON_DIR}/dmiasim/${f}")
      message(FATAL_ERROR "the Python package in ${PREFIX}/${PYTHON_DIR}/dmiasim lacks ${f}")
    endif()
  endforeach()
  run(${CMAKE_COMMAND} -E env "PYTHONPATH=${PREFIX}/${PYTHON_DIR}" PYTHONDONTWRITEBYTECODE=1
      "${PYTHON}" "${CMAKE_CURRENT_LIST_DIR}/check_python.py" "${SCENARIO}")
  if(NOT run_out MATCHES "^${PREFIX}/${PYTHON_DIR}/dmiasim/__init__.py reached")
    message(FATAL_ERROR "installed Python module: ${run_out}")
  endif()
endif()

run("${PREFIX}/bin/dmiasim" --version)
if(NOT run_out STREQUAL "dmiasim ${VERSION}\n")
  message(FATAL_ERROR "installed dmiasim --version printed '${run_out}'")
endif()

# The consumer sees only the prefix (and the system packages dmiasim depends on).
run(${CMAKE_COMMAND} -S "${CONSUMER_SRC}" -B "${CONSUMER_BUILD}" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DDMIASIM_CONSUMER_EXPECT_RENDER=${WITH_RENDER}"
    # The build's own flags: a sanitizer build's libraries need the sanitizer runtime.
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build "${CONSUMER_BUILD}")
run("${CONSUMER_BUILD}/consumer" "${SCENARIO}")
message(STATUS "consumer: ${run_out}")
if(NOT run_out MATCHES "^outcome reached ")
  message(FATAL_ERROR "unexpected consumer output: ${run_out}")
endif()

# The plugin example: a planner registered under its own name, run by dmiasim's run and compare
# subcommands (dmiasim::app) next to the built-in planners.
run(${CMAKE_COMMAND} -S "${PLUGIN_SRC}" -B "${PLUGIN_BUILD}" -G "${GENERATOR}" -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
    "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build "${PLUGIN_BUILD}")
set(plugin "${PLUGIN_BUILD}/dmiasim-bfs")
run("${plugin}" run "${PLUGIN_SCENARIO}" --planner bfs --frames none --out "${PLUGIN_BUILD}/run" -q)
file(READ "${PLUGIN_BUILD}/run/summary.json" summary)
string(JSON planner GET "${summary}" planner)
string(JSON outcome GET "${summary}" outcome)
if(NOT planner STREQUAL "bfs" OR NOT outcome STREQUAL "reached")
  message(FATAL_ERROR "plugin run: planner '${planner}', outcome '${outcome}' (expected bfs, reached)")
endif()
run("${plugin}" compare "${PLUGIN_SCENARIO}" --planners dmia,astar,bfs --seeds 1-2 --out "${PLUGIN_BUILD}/compare" -q)
message(STATUS "plugin compare:\n${run_out}")
if(NOT run_out MATCHES "\nbfs +[0-9]" OR NOT run_out MATCHES "\nastar +[0-9]" OR NOT run_out MATCHES "\ndmia +[0-9]")
  message(FATAL_ERROR "plugin compare: no rows for dmia, astar and bfs:\n${run_out}")
endif()
file(READ "${PLUGIN_BUILD}/compare/compare.json" cj)
string(JSON bfs_runs GET "${cj}" rows bfs runs)
string(JSON bfs_ratio GET "${cj}" rows bfs ratio_events)
if(NOT bfs_runs EQUAL 2 OR bfs_ratio LESS 2)
  message(FATAL_ERROR "plugin compare.json: bfs runs ${bfs_runs}, ratio events ${bfs_ratio}")
endif()
# An unknown name is still refused, exit 2, with the registered name in the list.
execute_process(COMMAND "${plugin}" compare "${PLUGIN_SCENARIO}" --planners bfs,nope --seeds 1 -q
  RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT rc EQUAL 2 OR NOT err MATCHES "unknown planner 'nope'.*bfs")
  message(FATAL_ERROR "plugin compare with an unknown planner: exit ${rc}, ${err}")
endif()
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}" "${PLUGIN_BUILD}")
