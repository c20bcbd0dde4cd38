# DMIASIM_FUZZ=ON: every dmiasim target (tests too) is built with clang's fuzzer instrumentation
# and AddressSanitizer + UndefinedBehaviorSanitizer; fuzz/CMakeLists.txt then links the targets
# with libFuzzer. The asan preset turns it on, so one build serves the sanitized test suite and
# the fuzzers. Included from the top-level CMakeLists.txt before any module.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DMIASIM_FUZZ needs clang (libFuzzer): configure with "
                      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 (see tools/fuzz)")
endif()
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)
