# The fuzz corpora (fuzz/corpus/<target>/: committed crash inputs and seeds) replayed as ordinary
# tests: each target's LLVMFuzzerTestOneInput linked with fuzz/replay_main.cc instead of libFuzzer
# (under DMIASIM_FUZZ=ON every target is compiled with -fsanitize=fuzzer-no-link, which needs no
# libFuzzer at link time, as for every other test).
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)
foreach(t ${DMIASIM_FUZZ_TARGETS})
  if(t STREQUAL "simulate" AND NOT TARGET dmiasim_planners)
    continue()
  endif()
  add_executable(fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${t}.cc ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cc)
  target_link_libraries(fuzz_replay_${t} PRIVATE ${DMIASIM_FUZZ_DEPS_${t}} dmiasim_warnings)
  target_compile_definitions(fuzz_replay_${t} PRIVATE DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz/replay_${t} COMMAND fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${t})
endforeach()
