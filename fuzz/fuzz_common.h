// Shared bits of the libFuzzer targets: every target feeds bytes to one loader and accepts
// InputError (the loaders' one way to reject input); anything else (a crash, a sanitizer report,
// another exception escaping) is a finding.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dmiasim::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// For loaders that only read files: the input written to a per-process file in /dev/shm (or
/// /tmp), overwritten each iteration. Returns its path.
inline const std::string& scratch_file(const char* suffix, const std::uint8_t* data, std::size_t size) {
  static const std::string path = [&] {
    const char* base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    std::string p = std::string(base) + "/dmiasim-fuzz-" + std::to_string(::getpid()) + suffix;
    return p;
  }();
  static const bool cleanup = [] {
    std::atexit([] { std::remove(path.c_str()); });
    return true;
  }();
  (void)cleanup;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();  // the harness itself is broken
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace dmiasim::fuzz
