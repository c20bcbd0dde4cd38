# Every scenario file with an `expect:` block is a regression test: run it and check.
if(NOT TARGET dmiasim)
  return()
endif()
file(GLOB_RECURSE _scenarios CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/scenarios
     ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
list(SORT _scenarios)
foreach(rel ${_scenarios})
  file(STRINGS ${PROJECT_SOURCE_DIR}/scenarios/${rel} _expect REGEX "^expect:")
  if(NOT _expect)
    continue()
  endif()
  string(REGEX REPLACE "\\.yaml$" "" _stem ${rel})
  add_test(NAME scenario/${rel}
           COMMAND dmiasim run ${PROJECT_SOURCE_DIR}/scenarios/${rel}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/out/${_stem} --force --frames none --check --quiet)
  set_tests_properties(scenario/${rel} PROPERTIES TIMEOUT 60 LABELS scenario)
endforeach()
