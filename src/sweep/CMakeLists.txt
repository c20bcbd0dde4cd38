# Parameter sweeps (dmiasim sweep) and merged reports (dmiasim report).
# The pure pieces (grid, results file, statistics, report) need no simulation.
dmiasim_module(sweep_core SOURCES grid.cc results.cc stats.cc paired_stats.cc report.cc
  DEPS dmiasim::sim_checks dmiasim::core dmiasim::planners nlohmann_json::nlohmann_json)
dmiasim_module(sweep SOURCES sweep.cc
  DEPS dmiasim::sweep_core dmiasim::study dmiasim::sim dmiasim::scenario dmiasim::model dmiasim::planners Threads::Threads)
# The dmiasim executable (src/app) is defined after the modules; link this module into it once
# the whole tree is read, so src/app/CMakeLists.txt needs no change.
function(_dmiasim_link_sweep_into_app)
  if(TARGET dmiasim)
    target_link_libraries(dmiasim PRIVATE dmiasim::sweep)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _dmiasim_link_sweep_into_app)
