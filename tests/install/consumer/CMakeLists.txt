# A project outside the dmiasim tree that uses the installed package, as a downstream user would.
cmake_minimum_required(VERSION 3.25)
project(dmiasim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dmiasim 0.1 CONFIG REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE dmiasim::sim dmiasim::planners dmiasim::cost dmiasim::sweep_core)
