include(GoogleTest)
# Where the MovingAI benchmark data lives; tests that need it skip themselves when it is absent.
set(DMIASIM_MOVINGAI_DIR "${PROJECT_SOURCE_DIR}/../shared/data/movingai" CACHE PATH
    "Folder with the MovingAI benchmark maps and scenarios (tests skip when absent)")

# dmiasim_test(NAME SOURCES... DEPS ...): a GoogleTest binary registered test by test with CTest.
function(dmiasim_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main GTest::gmock dmiasim_warnings)
  target_compile_definitions(${name} PRIVATE
    DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DMIASIM_MOVINGAI_DIR_DEFAULT="${DMIASIM_MOVINGAI_DIR}")
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES ENVIRONMENT "DMIASIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 30)
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${_test_dirs})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${dir} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
