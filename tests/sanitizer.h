// DMIASIM_UNDER_ASAN: defined when the test is built with AddressSanitizer (GCC's and clang's
// spellings), for tests that need an address-space limit, which its shadow memory cannot run under.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define DMIASIM_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DMIASIM_UNDER_ASAN 1
#endif
#endif
