# A planner of your own in dmiasim's loop, built against the installed package:
#   cmake -S examples/cpp-planner -B build/cpp-planner -DCMAKE_PREFIX_PATH=<dmiasim install prefix>
#   cmake --build build/cpp-planner
#   build/cpp-planner/dmiasim-bfs compare scenarios/paper/fig7-crawler.yaml --planners dmia,astar,bfs --seeds 1-5
cmake_minimum_required(VERSION 3.25)
project(dmiasim_cpp_planner LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dmiasim 0.1 CONFIG REQUIRED)
add_executable(dmiasim-bfs main.cc bfs_planner.cc)
# dmiasim::app: the run and compare subcommands; dmiasim::planners: the planner registry.
target_link_libraries(dmiasim-bfs PRIVATE dmiasim::app dmiasim::planners dmiasim::cost)
