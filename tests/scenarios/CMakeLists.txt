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

# The paper scenarios again over seeds 1-5 (a randomised planner is checked over several
# seeds, not one): `dmiasim sweep --check` checks every run against the file's expect block and
# exits 1 if one fails. The folder is removed first, so a rerun runs (and checks) every seed.
foreach(rel ${_scenarios})
  if(NOT rel MATCHES "^paper/")
    continue()
  endif()
  string(REGEX REPLACE "\\.yaml$" "" _stem ${rel})
  set(_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds/${_stem})
  add_test(NAME scenario-seeds/${rel}
           COMMAND sh -c "rm -rf \"$1\" && \"$0\" sweep \"$2\" --seeds 1-5 --jobs 1 --check --quiet --out \"$1\""
                   $<TARGET_FILE:dmiasim> ${_dir} ${PROJECT_SOURCE_DIR}/scenarios/${rel})
  set_tests_properties(scenario-seeds/${rel} PROPERTIES TIMEOUT 300 LABELS scenario)
endforeach()
