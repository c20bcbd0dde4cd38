cmake_minimum_required(VERSION 3.25)
project(dmiasim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DMIASIM_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(DMIASIM_BUILD_BENCHMARKS "Build the Google Benchmark targets" ${PROJECT_IS_TOP_LEVEL})
option(DMIASIM_WITH_RENDER "Build the OSMesa frame renderer" ON)
option(DMIASIM_WERROR "Treat warnings as errors" OFF)
option(DMIASIM_FUZZ "Build the libFuzzer targets in fuzz/ (clang; everything gets ASan+UBSan)" OFF)
if(DMIASIM_FUZZ)
  include(fuzz/sanitize.cmake)
endif()

find_package(box2d CONFIG REQUIRED)
find_package(Eigen3 CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
# The frame PNG writer's deflate stage (src/image/png.cc); Debian libdeflate-dev.
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET libdeflate)
if(DMIASIM_WITH_RENDER)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  # Frame text (render/scene/font.cc, its only includer); without it a bitmap font is used.
  find_package(Freetype)
endif()
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)  # yaml-cpp 0.7 exports no namespace
endif()
# The Python module dmiasim (python/): on by default where pybind11 and a python3 with numpy are
# found. Off in the sanitizer build (DMIASIM_FUZZ, the asan preset): an instrumented extension
# needs the ASan runtime preloaded into the interpreter; tests/python reports itself skipped there.
set(DMIASIM_PYTHON_WHY "")
set(_dmiasim_python_default OFF)
if(DMIASIM_FUZZ)
  set(DMIASIM_PYTHON_WHY "the sanitizer build (DMIASIM_FUZZ, asan preset) leaves the Python module out")
else()
  include(cmake/DmiasimPython.cmake)
  set(_dmiasim_python_default ${DMIASIM_PYTHON_OK})
endif()
option(DMIASIM_PYTHON "Build the Python module dmiasim (pybind11)" ${_dmiasim_python_default})
if(DMIASIM_PYTHON AND NOT DMIASIM_PYTHON_OK)
  message(FATAL_ERROR "DMIASIM_PYTHON=ON, but: ${DMIASIM_PYTHON_WHY}")
endif()
if(NOT DMIASIM_PYTHON AND DMIASIM_PYTHON_WHY STREQUAL "")
  set(DMIASIM_PYTHON_WHY "DMIASIM_PYTHON is OFF")
endif()

# Every dmiasim target gets the same warnings through this interface target.
add_library(dmiasim_warnings INTERFACE)
target_compile_options(dmiasim_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${DMIASIM_WERROR}>:-Werror>)
add_library(dmiasim::warnings ALIAS dmiasim_warnings)

# dmiasim_module(NAME SOURCES... DEPS ...): a static library dmiasim_NAME aliased dmiasim::NAME.
# TEST_ONLY: for tests and benchmarks; not installed (a build of the CLI alone never makes it).
function(dmiasim_module name)
  cmake_parse_arguments(M "TEST_ONLY" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(dmiasim_${name} STATIC ${M_SOURCES})
  add_library(dmiasim::${name} ALIAS dmiasim_${name})
  target_include_directories(dmiasim_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:include/dmiasim>)
  target_link_libraries(dmiasim_${name} PUBLIC ${M_DEPS} PRIVATE dmiasim_warnings ${M_PRIVATE_DEPS})
  set_target_properties(dmiasim_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name})
  if(NOT M_TEST_ONLY)
    set_property(GLOBAL APPEND PROPERTY DMIASIM_MODULES dmiasim_${name})
  endif()
endfunction()

add_subdirectory(src)
if(DMIASIM_WITH_RENDER)
  add_subdirectory(render)
endif()
add_subdirectory(src/app)
if(DMIASIM_PYTHON)
  add_subdirectory(python)
endif()
if(DMIASIM_FUZZ)
  add_subdirectory(fuzz)
endif()

if(DMIASIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
if(DMIASIM_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

# ---- install: the binary, the module libraries, their headers and a CMake package ----------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
get_property(_dmiasim_modules GLOBAL PROPERTY DMIASIM_MODULES)
install(TARGETS ${_dmiasim_modules} dmiasim_warnings EXPORT dmiasimTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set_target_properties(dmiasim_warnings PROPERTIES EXPORT_NAME warnings)
if(TARGET dmiasim)
  install(TARGETS dmiasim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dmiasim FILES_MATCHING PATTERN "*.h"
  REGEX "scenario/load/" EXCLUDE)  # the loader's private header (includes yaml-cpp)
if(DMIASIM_WITH_RENDER)
  install(DIRECTORY render/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dmiasim/render FILES_MATCHING PATTERN "*.h")
endif()
install(EXPORT dmiasimTargets NAMESPACE dmiasim:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmiasim)
set(DMIASIM_CONFIG_WITH_RENDER ${DMIASIM_WITH_RENDER})
configure_package_config_file(cmake/dmiasimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dmiasimConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmiasim)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dmiasimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dmiasimConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/dmiasimConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/dmiasim)
