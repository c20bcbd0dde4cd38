# Parameter sweeps (dmiasim sweep) and merged reports (dmiasim report), above the study layer:
# the grid, the results file, the report and the sweep engine.
dmiasim_module(sweep SOURCES grid.cc results.cc report.cc sweep.cc
  DEPS dmiasim::study dmiasim::sim dmiasim::scenario dmiasim::model dmiasim::planners dmiasim::core
       nlohmann_json::nlohmann_json Threads::Threads)
# The dmiasim executable (src/app) is defined after the modules; link this module into it once
# the whole tree is read, so src/app/CMakeLists.txt needs no change.
function(_dmiasim_link_sweep_into_app)
  if(TARGET dmiasim)
    target_link_libraries(dmiasim PRIVATE dmiasim::sweep)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _dmiasim_link_sweep_into_app)
