# libFuzzer targets (DMIASIM_FUZZ=ON, clang): one per loader of untrusted files, and one that
# simulates. Every fuzz_<name>.cc here is a target (tools/fuzz finds them the same way); tools/fuzz
# builds them in build/fuzz and runs each for FUZZ_SECONDS; see fuzz/README.md.
include(${CMAKE_CURRENT_LIST_DIR}/targets.cmake)
foreach(t ${DMIASIM_FUZZ_TARGETS})
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_link_libraries(fuzz_${t} PRIVATE ${DMIASIM_FUZZ_DEPS_${t}} dmiasim_warnings)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_custom_target(fuzzers)
foreach(t ${DMIASIM_FUZZ_TARGETS})
  add_dependencies(fuzzers fuzz_${t})
endforeach()
