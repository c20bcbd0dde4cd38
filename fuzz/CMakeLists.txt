# libFuzzer targets (DMIASIM_FUZZ=ON, clang): one per loader of untrusted files. tools/fuzz builds
# them in build/fuzz and runs each for FUZZ_SECONDS; see fuzz/README.md.
set(_fuzz_targets scenario movingai_map movingai_scen gppc map_image)
foreach(t ${_fuzz_targets})
  add_executable(fuzz_${t} fuzz_${t}.cc)
  target_link_libraries(fuzz_${t} PRIVATE dmiasim::scenario dmiasim::model dmiasim::image dmiasim_warnings)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE DMIASIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
add_custom_target(fuzzers)
foreach(t ${_fuzz_targets})
  add_dependencies(fuzzers fuzz_${t})
endforeach()
