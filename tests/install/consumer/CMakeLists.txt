# A project outside the dmiasim tree that uses the installed package, as a downstream user would.
cmake_minimum_required(VERSION 3.25)
project(dmiasim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dmiasim 0.1 CONFIG REQUIRED)
# Every module of the package is there as a namespaced imported target.
foreach(m core image scenario model lattice cost planner planner_astar planner_dstar_lite
          planner_clonal planners physics sim study sweep)
  if(NOT TARGET dmiasim::${m})
    message(FATAL_ERROR "find_package(dmiasim) gave no target dmiasim::${m}")
  endif()
endforeach()
if(DMIASIM_CONSUMER_EXPECT_RENDER AND NOT TARGET dmiasim::render)
  message(FATAL_ERROR "find_package(dmiasim) gave no target dmiasim::render")
endif()
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE dmiasim::sweep dmiasim::sim dmiasim::planners dmiasim::cost)
